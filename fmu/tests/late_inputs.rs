//! A master that sets the body's inputs only after initialization (libcosim does) starts where it said:
//! before the first step a moved position lays the initial state out again, with no jump warning and the
//! same bits as an initialization at that position; after the first step a jump is still a jump.

mod common;
use common::*;

const H: f64 = 0.002;

/// Four steps of a 1 m/s entry from `y0`, every output as bits after each.
fn entry(inst: &Instance, y0: f64) -> Vec<Vec<u64>> {
    (0..4)
        .map(|k| {
            let t = k as f64 * H;
            inst.set_inputs(0.5, y0 - t, 0.0, -1.0);
            assert_eq!(inst.do_step(t, H), OK, "{:#?}", inst.log.take());
            inst.output_bits()
        })
        .collect()
}

#[test]
fn inputs_set_after_initialization_lay_the_start_out_again() {
    let fmu = Fmu::load();
    // Near the surface (the bottom 2 mm above it) and half under water: the re-laid fluid must leave
    // the body's place empty at either.
    for y0 in [0.357, 0.3] {
        let (_d1, uri) = resources("told");
        let told = fmu.instantiate("told", None, &uri);
        told.initialize(COARSE_DX, 0.5, y0, 0.0, -1.0);
        let expected = entry(&told, y0);

        let (_d2, uri) = resources("late");
        let late = fmu.instantiate("late", None, &uri);
        // Initialized at the start values (the body 0.5 m above the water), then told where it starts.
        assert_eq!(late.setup(0.0), OK);
        assert_eq!(late.enter(), OK);
        assert_eq!(late.set_real("numerics.dx", COARSE_DX), OK);
        assert_eq!(late.exit(), OK);
        assert_eq!(late.get_real("body.y"), 0.855);
        let got = entry(&late, y0);
        let log = late.log.take();
        assert!(
            log.iter().all(|m| m.status == OK),
            "no warning, no error: {log:#?}"
        );
        assert_eq!(got, expected, "y0 = {y0}");
    }
}

#[test]
fn after_the_first_step_a_moved_position_is_a_jump() {
    let fmu = Fmu::load();
    let (_dir, uri) = resources("jump");
    let inst = fmu.instantiate("jump", None, &uri);
    inst.initialize(COARSE_DX, 0.5, 0.6, 0.0, 0.0);
    assert_eq!(inst.do_step(0.0, H), OK);
    inst.set_inputs(0.5, 0.5, 0.0, 0.0);
    assert_eq!(inst.do_step(H, H), WARNING);
    assert!(inst.log.has("the body jumps there"));
}
