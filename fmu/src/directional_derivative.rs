//! The directional derivatives the FMU provides: the fluid force's response to the body's acceleration.
//!
//! A body accelerating at a pushes the water, which pushes back with −M a, M the added-mass matrix
//! (Newman 1977, *Marine Hydrodynamics*, §4.13). The solver measures M at the end of every communication
//! step from the pressure responses to unit accelerations (the output `added_mass` is M_yy), so over the
//! next step the force outputs respond to the inputs `body.ax`, `body.ay` as
//!
//!   ∂F_i/∂a_j = −M_ij   for F = force.x/y, force.pressure.x/y and force_mean.x/y,
//!
//! the viscous parts and the torque (the pressure on a circle has no moment) not at all. That is the
//! Jacobian a master needs to couple a light body stably (added-mass partitioned coupling: it moves −M a
//! to the body's side of Newton's law). It holds for the acceleration held over one step, at the geometry
//! of the step's start; the force's dependence on position and velocity is not provided (the master
//! cannot be given it without re-stepping the fluid) and asking for it is an error that says so. A refused
//! request changes nothing (the instance stays in its state, as for the functions not provided).

use crate::fmu_error::FmuError;
use crate::variables::Var;

/// The knowns a derivative may be taken with respect to, and the column of M each one is.
fn column(known: Var) -> Option<usize> {
    match known {
        Var::BodyAx => Some(0),
        Var::BodyAy => Some(1),
        _ => None,
    }
}

/// The row of −M each unknown is (`Some(None)`: an output that does not respond to the acceleration).
fn row(unknown: Var) -> Option<Option<usize>> {
    match unknown {
        Var::ForceX | Var::ForcePressureX | Var::ForceMeanX => Some(Some(0)),
        Var::ForceY | Var::ForcePressureY | Var::ForceMeanY => Some(Some(1)),
        Var::ForceViscousX | Var::ForceViscousY | Var::Torque => Some(None),
        _ => None,
    }
}

/// The outputs whose derivative is provided (ModelStructure declares their dependence on the knowns).
pub const DIFFERENTIATED_OUTPUTS: [Var; 9] = [
    Var::ForceX,
    Var::ForceY,
    Var::Torque,
    Var::ForcePressureX,
    Var::ForcePressureY,
    Var::ForceViscousX,
    Var::ForceViscousY,
    Var::ForceMeanX,
    Var::ForceMeanY,
];

/// The inputs the force outputs depend on directly (through the added mass).
pub const DIFFERENTIATION_INPUTS: [Var; 2] = [Var::BodyAx, Var::BodyAy];

/// dv_unknown = J dv_known with J_ij = ∂unknown_i/∂known_j from the added-mass matrix `m` (row-major).
pub fn directional_derivative(
    m: [[f64; 2]; 2],
    unknowns: &[u32],
    knowns: &[u32],
    dv_known: &[f64],
    dv_unknown: &mut [f64],
) -> Result<(), FmuError> {
    let name = |vr: u32| Var::from_value_reference(vr).map(|v| v.spec().name);
    let mut da = [0.0; 2];
    for (&vr, &dv) in knowns.iter().zip(dv_known) {
        let var = Var::from_value_reference(vr).ok_or_else(|| {
            FmuError::unsupported(format!("no variable has value reference {vr}"))
        })?;
        let j = column(var).ok_or_else(|| {
            FmuError::unsupported(format!(
                "the derivative with respect to `{}` (value reference {vr}) is not provided: only with \
                 respect to body.ax and body.ay (the added-mass matrix)",
                name(vr).unwrap_or("?")
            ))
        })?;
        if !dv.is_finite() {
            return Err(FmuError::unsupported(format!(
                "dvKnown for `{}` is {dv}, not a finite number",
                name(vr).unwrap_or("?")
            )));
        }
        da[j] += dv;
    }
    for (&vr, out) in unknowns.iter().zip(dv_unknown.iter_mut()) {
        let var = Var::from_value_reference(vr).ok_or_else(|| {
            FmuError::unsupported(format!("no variable has value reference {vr}"))
        })?;
        let r = row(var).ok_or_else(|| {
            FmuError::unsupported(format!(
                "the derivative of `{}` (value reference {vr}) is not provided: only of the force outputs \
                 (force.x/y, force.pressure.x/y, force.viscous.x/y, force_mean.x/y, torque)",
                name(vr).unwrap_or("?")
            ))
        })?;
        *out = r.map_or(0.0, |i| -(m[i][0] * da[0] + m[i][1] * da[1]));
    }
    Ok(())
}

/// FMI 3's adjoint derivative: sensitivity = Jᵀ seed, the seed over the unknowns and the sensitivity
/// over the knowns, from the same Jacobian as [`directional_derivative`] (one column per known).
pub fn adjoint_derivative(
    m: [[f64; 2]; 2],
    unknowns: &[u32],
    knowns: &[u32],
    seed: &[f64],
    sensitivity: &mut [f64],
) -> Result<(), FmuError> {
    if let Some(bad) = seed.iter().find(|s| !s.is_finite()) {
        return Err(FmuError::unsupported(format!(
            "a seed is {bad}, not a finite number"
        )));
    }
    let mut column = vec![0.0; unknowns.len()];
    for (k, out) in sensitivity.iter_mut().enumerate() {
        directional_derivative(m, unknowns, &knowns[k..=k], &[1.0], &mut column)?;
        *out = column.iter().zip(seed).map(|(j, s)| j * s).sum();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const M: [[f64; 2]; 2] = [[9.0, 0.5], [0.25, 12.0]];

    #[test]
    fn the_force_responds_to_the_acceleration_through_minus_the_added_mass() {
        let unknowns =
            [Var::ForceX, Var::ForceY, Var::Torque, Var::ForceMeanY].map(Var::value_reference);
        let knowns = [Var::BodyAy.value_reference()];
        let mut out = [f64::NAN; 4];
        directional_derivative(M, &unknowns, &knowns, &[2.0], &mut out).unwrap();
        assert_eq!(out, [-1.0, -24.0, 0.0, -24.0]);
        // Both knowns at once: the directional derivative along (1, 1).
        let knowns = [Var::BodyAx, Var::BodyAy].map(Var::value_reference);
        directional_derivative(M, &unknowns[..2], &knowns, &[1.0, 1.0], &mut out[..2]).unwrap();
        assert_eq!(out[..2], [-9.5, -12.25]);
    }

    #[test]
    fn the_adjoint_is_the_transposed_jacobian() {
        let unknowns = [Var::ForceX, Var::ForceY].map(Var::value_reference);
        let knowns = [Var::BodyAx, Var::BodyAy].map(Var::value_reference);
        let mut out = [f64::NAN; 2];
        adjoint_derivative(M, &unknowns, &knowns, &[1.0, 2.0], &mut out).unwrap();
        assert_eq!(out, [-(9.0 + 2.0 * 0.25), -(0.5 + 2.0 * 12.0)]);
    }

    #[test]
    fn other_knowns_and_unknowns_are_refused_by_name() {
        let mut out = [0.0];
        let e = directional_derivative(
            M,
            &[Var::ForceY.value_reference()],
            &[Var::BodyY.value_reference()],
            &[1.0],
            &mut out,
        )
        .unwrap_err();
        assert!(
            e.message.contains("`body.y`") && e.message.contains("body.ax and body.ay"),
            "{}",
            e.message
        );
        let e = directional_derivative(
            M,
            &[Var::Penetration.value_reference()],
            &[Var::BodyAy.value_reference()],
            &[1.0],
            &mut out,
        )
        .unwrap_err();
        assert!(e.message.contains("`penetration`"), "{}", e.message);
        let e = directional_derivative(
            M,
            &[Var::ForceY.value_reference()],
            &[Var::BodyAy.value_reference()],
            &[f64::NAN],
            &mut out,
        )
        .unwrap_err();
        assert!(e.message.contains("not a finite number"), "{}", e.message);
    }
}
