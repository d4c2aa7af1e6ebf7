//! fmi2GetDirectionalDerivative: the force's response to the body's acceleration is −M, the added-mass
//! matrix the solver measured at the end of the step (src/directional_derivative.rs).

mod common;
use common::*;
use std::ptr::null;

/// dvUnknown for the given unknowns along dvKnown, and the call's status.
fn derivative(
    inst: &Instance,
    unknowns: &[&str],
    knowns: &[&str],
    dv: &[f64],
) -> (Status, Vec<f64>) {
    let unknowns: Vec<_> = unknowns.iter().map(|n| vr(n)).collect();
    let knowns: Vec<_> = knowns.iter().map(|n| vr(n)).collect();
    let mut out = vec![f64::NAN; unknowns.len()];
    // SAFETY: live instance; the arrays hold the counts given.
    let status = unsafe {
        (inst.fmu.f.fmi2GetDirectionalDerivative)(
            inst.c,
            unknowns.as_ptr(),
            unknowns.len(),
            knowns.as_ptr(),
            knowns.len(),
            dv.as_ptr(),
            out.as_mut_ptr(),
        )
    };
    (status, out)
}

/// A cylinder held with its centre 0.15 m deep: ∂force.y/∂body.ay is −added_mass, the heave added mass
/// the FMU reports, to the bit; the horizontal and vertical responses are negative (the water resists);
/// the torque and the viscous parts do not respond; a saved state restores the derivative with it.
#[test]
fn the_force_responds_to_the_acceleration_through_minus_the_added_mass() {
    let fmu = Fmu::load();
    let (_dir, uri) = resources("derivative");
    let inst = fmu.instantiate("derivative", None, &uri);
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.enter(), OK);
    let (status, _) = derivative(&inst, &["force.y"], &["body.ay"], &[1.0]);
    assert_eq!(status, ERROR);
    assert!(inst.log.has("after fmi2ExitInitializationMode"));
    assert_eq!(inst.set_real("numerics.dx", COARSE_DX), OK);
    inst.set_inputs(0.5, 0.15, 0.0, 0.0);
    assert_eq!(inst.exit(), OK, "{:#?}", inst.log.take());
    for k in 0..3 {
        assert_eq!(
            inst.do_step(k as f64 * 0.002, 0.002),
            OK,
            "{:#?}",
            inst.log.take()
        );
    }
    let added_mass = inst.get_real("added_mass");
    assert!(
        added_mass > 5.0,
        "a submerged cylinder's heave added mass is about ρπr² = 9.5 kg/m: {added_mass}"
    );
    let (status, d) = derivative(
        &inst,
        &[
            "force.y",
            "force.x",
            "torque",
            "force.viscous.y",
            "force_mean.y",
            "force.pressure.y",
        ],
        &["body.ay"],
        &[1.0],
    );
    assert_eq!(status, OK, "{:#?}", inst.log.take());
    assert_eq!(d[0], -added_mass);
    assert_eq!((d[2], d[3]), (0.0, 0.0));
    assert_eq!((d[4], d[5]), (d[0], d[0]));
    // Coupling across the axes is small next to the heave term (the basin is symmetric about x = 0.5).
    assert!(d[1].abs() < 0.05 * added_mass, "{d:?}");
    let (_, sway) = derivative(&inst, &["force.x"], &["body.ax"], &[1.0]);
    assert!(sway[0] < -5.0, "{sway:?}");
    // Linear in dvKnown, both knowns at once.
    let (_, both) = derivative(&inst, &["force.y"], &["body.ax", "body.ay"], &[2.0, 3.0]);
    assert!(
        (both[0] - (2.0 * d[1] + 3.0 * d[0])).abs() <= 1e-12 * added_mass,
        "{both:?}"
    );
    let (status, saved) = inst.get_state();
    assert_eq!(status, OK);
    assert_eq!(inst.do_step(0.006, 0.002), OK);
    assert_eq!(inst.set_state(saved), OK);
    assert_eq!(
        derivative(&inst, &["force.y"], &["body.ay"], &[1.0]).1[0],
        d[0]
    );
    // Refused, the state kept: a derivative not provided, a NaN direction, NULL arrays with a count.
    let (status, _) = derivative(&inst, &["force.y"], &["body.vy"], &[1.0]);
    assert_eq!(status, ERROR);
    assert!(inst.log.has("with respect to `body.vy`"));
    let (status, _) = derivative(&inst, &["wall.left.force"], &["body.ay"], &[1.0]);
    assert_eq!(status, ERROR);
    assert!(inst.log.has("`wall.left.force`"));
    let (status, _) = derivative(&inst, &["force.y"], &["body.ay"], &[f64::NAN]);
    assert_eq!(status, ERROR);
    assert_eq!(
        inst.do_step(0.006, 0.002),
        OK,
        "the instance goes on: {:#?}",
        inst.log.take()
    );
    // NULL arrays with a count break the calling contract, as for every function: the error state.
    // SAFETY: live instance; NULL arrays with non-zero counts are what is tested.
    let status = unsafe {
        (inst.fmu.f.fmi2GetDirectionalDerivative)(
            inst.c,
            null(),
            1,
            null(),
            1,
            null(),
            std::ptr::null_mut(),
        )
    };
    assert_eq!(status, ERROR);
    assert!(inst.log.has("vUnknown_ref is NULL"));
}
