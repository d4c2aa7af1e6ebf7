//! Extreme but legal inputs through the FMU (issue 17), on the coarse scene (dx = 20 mm, r = 65 mm):
//! an impact at 20 m/s, a cylinder touching the floor or a wall, a communication step of 0.1 s and a
//! body that jumps 10 dx between steps. Each step gives a result with finite outputs, or fmi2Error /
//! fmi2Discard with a logged message; never a NaN, never a panic.

mod common;
use common::*;

const R: f64 = 0.065;
const DX: f64 = COARSE_SCENE_DX;

fn initialized<'a>(fmu: &'a Fmu, name: &str, x: f64, y: f64, vx: f64, vy: f64) -> Instance<'a> {
    let (_dir, uri) = resources_with_scene(name, COARSE_SCENE);
    let inst = fmu.instantiate(name, None, &uri);
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.enter(), OK);
    inst.set_inputs(x, y, vx, vy);
    assert_eq!(inst.exit(), OK, "{:#?}", inst.log.take());
    inst.log.take();
    inst
}

/// Checks the contract for one step's status; returns it as a word for the summary.
fn checked(inst: &Instance, status: Status, what: &str) -> &'static str {
    let messages = inst.log.take();
    assert!(
        messages.iter().all(|m| !m.text.contains("internal error")),
        "{what}: {messages:#?}"
    );
    match status {
        OK | WARNING => {
            for name in OUTPUTS_REAL {
                let v = inst.get_real(name);
                assert!(v.is_finite(), "{what}: {name} = {v}");
            }
            if status == WARNING {
                assert!(
                    messages.iter().any(|m| m.status == WARNING),
                    "{what}: a warning without a message"
                );
                "warning"
            } else {
                "ok"
            }
        }
        DISCARD | ERROR => {
            assert!(
                messages
                    .iter()
                    .any(|m| m.status == status || m.status == ERROR),
                "{what}: status {status} without a message: {messages:#?}"
            );
            eprintln!("{what}: refused: {}", messages.last().unwrap().text);
            if status == ERROR {
                "error"
            } else {
                "discard"
            }
        }
        other => panic!("{what}: status {other}"),
    }
}

#[test]
fn an_impact_at_20_m_per_s_gives_finite_loads_or_a_refusal() {
    let fmu = Fmu::load();
    let speed = 20.0;
    let y0 = 0.3 + R + 0.002;
    let inst = initialized(&fmu, "impact 20", 0.5, y0, 0.0, -speed);
    let h = 2.5e-4;
    let (mut t, mut words, mut peak) = (0.0, Vec::new(), 0.0f64);
    // 40 steps: 0.2 m of travel, the bottom 0.1 m above the floor at the end.
    for _ in 0..40 {
        inst.set_inputs(0.5, y0 - speed * t, 0.0, -speed);
        let status = inst.do_step(t, h);
        let word = checked(&inst, status, "impact at 20 m/s");
        words.push(word);
        if status > WARNING {
            break;
        }
        peak = peak.max(inst.get_real("force.y"));
        t += h;
    }
    println!("impact at 20 m/s: {words:?}, peak force.y {peak:.1} N/m");
    assert!(words.iter().all(|w| *w == "ok"), "{words:?}");
    // The water pushes the cylinder up, far harder than its buoyancy (ρ g π r² = 130 N/m).
    assert!(peak > 1000.0, "peak {peak}");
}

#[test]
fn a_cylinder_touching_the_floor_or_a_wall_steps_or_is_refused_with_a_message() {
    let fmu = Fmu::load();
    for (what, x, y) in [
        ("touching the floor", 0.5, R + 1e-9),
        ("touching the left wall", R + 1e-9, 0.15),
        ("touching the right wall", 1.0 - R - 1e-9, 0.15),
        ("in the corner", R + 1e-9, R + 1e-9),
    ] {
        let (_dir, uri) = resources_with_scene(what, COARSE_SCENE);
        let inst = fmu.instantiate(what, None, &uri);
        assert_eq!(inst.setup(0.0), OK);
        assert_eq!(inst.enter(), OK);
        inst.set_inputs(x, y, 0.0, 0.0);
        let status = inst.exit();
        if status != OK {
            checked(&inst, status, what);
            println!("{what}: initialization refused");
            continue;
        }
        let mut words = Vec::new();
        let mut t = 0.0;
        for _ in 0..5 {
            inst.set_inputs(x, y, 0.0, 0.0);
            let status = inst.do_step(t, 2e-3);
            words.push(checked(&inst, status, what));
            if status > WARNING {
                break;
            }
            t += 2e-3;
        }
        println!("{what}: {words:?}");
    }
}

#[test]
fn a_communication_step_of_a_tenth_of_a_second_gives_finite_outputs() {
    let fmu = Fmu::load();
    let inst = initialized(&fmu, "long step", 0.5, 0.2, 0.0, 0.0);
    let mut words = Vec::new();
    for k in 0..3 {
        inst.set_inputs(0.5, 0.2, 0.0, 0.0);
        let status = inst.do_step(0.1 * k as f64, 0.1);
        words.push(checked(&inst, status, "h = 0.1 s"));
    }
    let buoyancy = 1000.0 * 9.81 * std::f64::consts::PI * R * R;
    let force = inst.get_real("force_mean.y");
    println!(
        "h = 0.1 s, fixed cylinder 0.1 m deep: {words:?}, force_mean.y {force:.1} N/m (buoyancy {buoyancy:.1}), {} sub-steps",
        inst.get_integer("solver.substeps")
    );
    assert!(words.iter().all(|w| *w == "ok"), "{words:?}");
    assert!((force / buoyancy - 1.0).abs() < 0.3, "force {force}");
}

#[test]
fn a_body_jumping_ten_spacings_between_steps_is_a_warning_with_finite_outputs() {
    let fmu = Fmu::load();
    // Half submerged, then 10 dx up into the air, back down into the water, then 10 dx sideways.
    let inst = initialized(&fmu, "jump", 0.5, 0.3, 0.0, 0.0);
    let mut words = Vec::new();
    let mut t = 0.0;
    let up = 0.3 + 10.0 * DX;
    for (x, y) in [
        (0.5, 0.3),
        (0.5, up),
        (0.5, up),
        (0.5, 0.3),
        (0.5 + 10.0 * DX, 0.3),
    ] {
        inst.set_inputs(x, y, 0.0, 0.0);
        let status = inst.do_step(t, 1e-3);
        words.push(checked(&inst, status, "jump of 10 dx"));
        t += 1e-3;
    }
    println!("body jumping 10 dx: {words:?}");
    assert_eq!(words, ["ok", "warning", "ok", "warning", "warning"]);
}
