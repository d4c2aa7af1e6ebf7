//! Several instances in one process (issue 17): four instances stepped at the same time in four threads
//! give the same bits as the same four stepped one after the other.

mod common;
use common::*;

const STEPS: usize = 15;
const H: f64 = 2e-3;

/// Instance k of the four: its own entry speed and position, so that no two compute the same thing.
fn run(fmu: &Fmu, uri: &str, k: usize) -> Vec<Vec<u64>> {
    let inst = fmu.instantiate(&format!("instance {k}"), None, uri);
    assert!(!inst.c.is_null());
    let x = 0.3 + 0.12 * k as f64;
    let speed = 1.0 + 0.5 * k as f64;
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.enter(), OK);
    inst.set_inputs(x, 0.37, 0.0, -speed);
    assert_eq!(inst.exit(), OK, "{:#?}", inst.log.take());
    let mut t = 0.0;
    (0..STEPS)
        .map(|_| {
            inst.set_inputs(x, 0.37 - speed * t, 0.0, -speed);
            assert_eq!(inst.do_step(t, H), OK, "{:#?}", inst.log.take());
            t += H;
            inst.output_bits()
        })
        .collect()
}

#[test]
fn four_instances_in_four_threads_give_the_bits_of_four_stepped_one_by_one() {
    let fmu = Fmu::load();
    let (_dir, uri) = resources_with_scene("concurrent", COARSE_SCENE);
    let one_by_one: Vec<_> = (0..4).map(|k| run(&fmu, &uri, k)).collect();
    let concurrent: Vec<_> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..4)
            .map(|k| {
                let (fmu, uri) = (&fmu, &uri);
                scope.spawn(move || run(fmu, uri, k))
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for k in 0..4 {
        assert_eq!(one_by_one[k], concurrent[k], "instance {k}");
    }
    assert_ne!(one_by_one[0], one_by_one[1], "the instances differ");
}
