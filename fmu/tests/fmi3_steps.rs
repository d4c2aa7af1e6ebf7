//! fmi3DoStep through the C ABI: the same outputs as fmi2DoStep to the bit, the early return at the
//! sub-step where the body touches (or leaves) the water, the intermediate updates, saved states, and
//! the directional derivative. All on the coarse scene (dx = 20 mm), a few milliseconds each.

mod common;
mod fmi3_common;
use fmi3_common::*;
use std::ffi::c_void;

/// The coarse scene's cylinder: bottom 5 mm above the water at t = 0, moving down at 1 m/s.
const Y0: f64 = 0.37;
const SPEED: f64 = 1.0;

fn initialized<'a>(
    fmu: &'a Fmu3,
    early_return: bool,
    env: Environment,
    update: bool,
) -> Instance3<'a> {
    let callback = update.then_some(on_update as IntermediateUpdate);
    let inst = fmu
        .instantiate(None, common::COARSE_SCENE, early_return, env, callback)
        .unwrap_or_else(|env| panic!("{:#?}", env.messages.borrow()));
    assert_eq!(inst.enter(), OK);
    inst.set_inputs(Y0, -SPEED);
    assert_eq!(inst.exit(), OK, "{:#?}", inst.env.messages.borrow());
    inst
}

fn bits3(inst: &Instance3) -> Vec<u64> {
    let mut bits: Vec<u64> = common::OUTPUTS_REAL
        .iter()
        .map(|n| inst.get(n).to_bits())
        .collect();
    bits.extend(["solver.substeps", "solver.ppe_iterations"].map(|n| inst.get_int(n) as u64));
    bits
}

/// A prescribed entry at 1 m/s through contact, 1 ms steps: fmi2DoStep and fmi3DoStep (with and
/// without intermediate updates) give the same bits in every output after every step.
#[test]
fn fmi2_and_fmi3_outputs_are_bit_equal_over_an_entry() {
    let fmu2 = common::Fmu::load();
    let (_dir, uri) = common::resources_with_scene("fmi3 equal", common::COARSE_SCENE);
    let two = fmu2.instantiate("two", None, &uri);
    assert_eq!(two.setup(0.0), OK);
    assert_eq!(two.enter(), OK);
    two.set_inputs(0.5, Y0, 0.0, -SPEED);
    assert_eq!(two.exit(), OK);
    let fmu = Fmu3::load();
    let three = initialized(&fmu, false, Environment::default(), false);
    let updated = initialized(&fmu, false, Environment::default(), true);
    assert_eq!(common::Instance::output_bits(&two), bits3(&three));
    let h = 1e-3;
    for k in 0..12 {
        let t = k as f64 * h;
        let y = Y0 - SPEED * t;
        two.set_inputs(0.5, y, 0.0, -SPEED);
        assert_eq!(two.do_step(t, h), OK);
        for inst in [&three, &updated] {
            inst.set_inputs(y, -SPEED);
            let step = inst.do_step(t, h);
            assert_eq!((step.status, step.early_return), (OK, false));
            assert_eq!(step.last_successful_time, t + h);
            assert_eq!(two.output_bits(), bits3(inst), "step {k}");
        }
    }
    assert!(
        two.get_real("force.y") > 0.0,
        "the body is in the water by 12 ms"
    );
}

/// With early return allowed, a long step from above the water returns at the sub-step where the
/// pressure load first appears: the same sub-step (to the bit of its time) at which an intermediate
/// update of a run without early return first reads a non-zero `force.pressure.y`. The next step starts
/// there. The cylinder starts with its bottom 85 mm above the water, falling at 2 m/s.
#[test]
fn the_early_return_lands_on_the_substep_of_contact() {
    let (y0, speed, h) = (0.45, 2.0, 0.05);
    let start = |early: bool, update: bool| {
        let callback = update.then_some(on_update_pressure as IntermediateUpdate);
        let inst = fmu_for_contact()
            .instantiate(
                None,
                common::COARSE_SCENE,
                early,
                Environment::default(),
                callback,
            )
            .unwrap_or_else(|env| panic!("{:#?}", env.messages.borrow()));
        assert_eq!(inst.enter(), OK);
        inst.set_inputs(y0, -speed);
        assert_eq!(inst.exit(), OK);
        inst
    };
    let watched = start(false, true);
    let step = watched.do_step(0.0, h);
    assert_eq!((step.status, step.early_return), (OK, false));
    let updates = watched.env.updates.borrow().clone();
    assert_eq!(updates.len() as i32, watched.get_int("solver.substeps"));
    let contact = updates
        .iter()
        .find(|u| u.1 != 0.0)
        .expect("contact within 50 ms")
        .0;
    // The bottom reaches the still water at 42.5 ms; the pressure acts from about 1 dx above it.
    assert!(contact > 0.025 && contact < 0.045, "contact at {contact} s");

    let early = start(true, false);
    let step = early.do_step(0.0, h);
    assert_eq!(step.status, OK, "{:#?}", early.env.messages.borrow());
    assert!(step.early_return);
    assert_eq!(step.last_successful_time, contact);
    assert!(early.get("force.pressure.y") != 0.0);
    // The next step starts where it returned; the body stays wet, so it runs to its end.
    let t = step.last_successful_time;
    early.set_inputs(y0 - speed * t, -speed);
    let next = early.do_step(t, h - t);
    assert_eq!((next.status, next.early_return), (OK, false));
    assert_eq!(next.last_successful_time, h);
    // A step that does not start where the instance is is refused.
    assert_eq!(early.do_step(h - 1e-3, 1e-3).status, ERROR);
}

fn fmu_for_contact() -> &'static Fmu3 {
    static FMU: std::sync::OnceLock<Fmu3> = std::sync::OnceLock::new();
    FMU.get_or_init(Fmu3::load)
}

/// A cylinder pulled up out of the water at 3 m/s (from half immersed) returns early where its
/// pressure load vanishes (it leaves), and not at the start (a body laid out in the water is wet from its first sub-step on, no event).
#[test]
fn the_early_return_also_marks_leaving_the_water() {
    let fmu = Fmu3::load();
    let inst = fmu
        .instantiate(
            None,
            common::COARSE_SCENE,
            true,
            Environment::default(),
            None,
        )
        .unwrap_or_else(|env| panic!("{:#?}", env.messages.borrow()));
    assert_eq!(inst.enter(), OK);
    inst.set_inputs(0.3, 3.0);
    assert_eq!(inst.exit(), OK);
    let mut t = 0.0;
    let mut returned = None;
    while t < 0.07 && returned.is_none() {
        inst.set_inputs(0.3 + 3.0 * t, 3.0);
        let wet_before = inst.get("force.pressure.y") != 0.0 || t == 0.0;
        let step = inst.do_step(t, 0.01);
        assert_eq!(step.status, OK, "{:#?}", inst.env.messages.borrow());
        if step.early_return {
            assert!(wet_before && t > 0.0, "no event at the first sub-step");
            returned = Some(step.last_successful_time);
        }
        t = step.last_successful_time;
    }
    let at = returned.expect("the cylinder leaves the water within 70 ms");
    assert_eq!(
        (inst.get("force.pressure.x"), inst.get("force.pressure.y")),
        (0.0, 0.0),
        "dry at {at} s"
    );
}

/// Intermediate updates after every sub-step: the outputs are readable inside (the last update reads
/// the step's final force), a DoStep inside is refused, and an early return requested at the first
/// update ends the step there.
#[test]
fn intermediate_updates_run_after_every_substep_and_can_ask_for_an_early_return() {
    let fmu = Fmu3::load();
    let inst = initialized(&fmu, true, Environment::default(), true);
    for k in 0..8 {
        let t = k as f64 * 1e-3;
        inst.set_inputs(Y0 - SPEED * t, -SPEED);
        let step = inst.do_step(t, 1e-3);
        if step.early_return {
            break;
        }
    }
    let updates = inst.env.updates.borrow().clone();
    assert!(updates.len() >= 4, "{updates:?}");
    assert!(
        updates.iter().all(|u| u.2 == OK && u.3 == ERROR),
        "{updates:?}"
    );
    assert!(updates.windows(2).all(|w| w[1].0 > w[0].0));
    assert_eq!(updates.last().unwrap().1, inst.get("force.y"));
    assert!(inst
        .env
        .has("illegal call sequence: not allowed in the `intermediate update mode` state"));

    // A 2 ms step crosses the 1 ms sync grid, so it has at least two sub-steps.
    let env = Environment {
        request_early_return_at: Some(0),
        ..Environment::default()
    };
    let asked = initialized(&fmu, true, env, true);
    let step = asked.do_step(0.0, 0.002);
    assert!(step.early_return);
    assert_eq!(step.last_successful_time, asked.env.updates.borrow()[0].0);
    assert!(step.last_successful_time < 0.002);
    assert_eq!(asked.env.updates.borrow().len(), 1);
}

/// A state saved with fmi3GetFMUState and restored with fmi3SetFMUState continues bit for bit.
#[test]
fn a_restored_state_continues_bit_for_bit() {
    let fmu = Fmu3::load();
    let inst = initialized(&fmu, false, Environment::default(), false);
    let mut state: *mut c_void = std::ptr::null_mut();
    // SAFETY: live instance, writable slot.
    assert_eq!(
        unsafe { (fmu.f.fmi3GetFMUState)(inst.inst, &mut state) },
        OK
    );
    let run = |inst: &Instance3| {
        for k in 0..6 {
            let t = k as f64 * 1e-3;
            inst.set_inputs(Y0 - SPEED * t, -SPEED);
            assert_eq!(inst.do_step(t, 1e-3).status, OK);
        }
        bits3(inst)
    };
    let first = run(&inst);
    // SAFETY: live instance and a state of it.
    assert_eq!(unsafe { (fmu.f.fmi3SetFMUState)(inst.inst, state) }, OK);
    assert_eq!(run(&inst), first);
    // SAFETY: live instance, writable slot.
    assert_eq!(
        unsafe { (fmu.f.fmi3FreeFMUState)(inst.inst, &mut state) },
        OK
    );
    assert!(state.is_null());
}

/// ∂force.y/∂body.ay through fmi3GetDirectionalDerivative is −added_mass to the bit, the adjoint gives
/// the same entry, and a seed of the wrong length is refused.
#[test]
fn the_directional_derivative_is_minus_the_added_mass() {
    let fmu = Fmu3::load();
    let inst = fmu
        .instantiate(
            None,
            common::COARSE_SCENE,
            false,
            Environment::default(),
            None,
        )
        .unwrap_or_else(|env| panic!("{:#?}", env.messages.borrow()));
    assert_eq!(inst.enter(), OK);
    inst.set_inputs(0.15, 0.0);
    assert_eq!(inst.exit(), OK);
    for k in 0..3 {
        assert_eq!(inst.do_step(k as f64 * 2e-3, 2e-3).status, OK);
    }
    let added_mass = inst.get("added_mass");
    assert!(added_mass > 5.0, "{added_mass}");
    let (unknowns, knowns) = ([vr("force.y"), vr("torque")], [vr("body.ay")]);
    let mut out = [f64::NAN; 2];
    // SAFETY: live instance; arrays of the counts given.
    unsafe {
        let f = &fmu.f;
        let s = (f.fmi3GetDirectionalDerivative)(
            inst.inst,
            unknowns.as_ptr(),
            2,
            knowns.as_ptr(),
            1,
            [1.0].as_ptr(),
            1,
            out.as_mut_ptr(),
            2,
        );
        assert_eq!(s, OK);
        assert_eq!(out, [-added_mass, 0.0]);
        let mut adjoint = [f64::NAN];
        let s = (f.fmi3GetAdjointDerivative)(
            inst.inst,
            unknowns.as_ptr(),
            2,
            knowns.as_ptr(),
            1,
            [1.0, 0.0].as_ptr(),
            2,
            adjoint.as_mut_ptr(),
            1,
        );
        assert_eq!(s, OK);
        assert_eq!(adjoint, [-added_mass]);
        let s = (f.fmi3GetDirectionalDerivative)(
            inst.inst,
            unknowns.as_ptr(),
            2,
            knowns.as_ptr(),
            1,
            [1.0, 1.0].as_ptr(),
            2,
            out.as_mut_ptr(),
            2,
        );
        assert_eq!(s, ERROR);
        assert!(inst.env.has("nSeed = 2"));
    }
}
