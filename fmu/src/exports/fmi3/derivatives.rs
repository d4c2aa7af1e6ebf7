//! Partial derivatives: the directional and adjoint derivatives of the force outputs with respect to the
//! acceleration inputs (−M, the added-mass matrix: `directional_derivative`, the same code as
//! `fmi2GetDirectionalDerivative`), and the output derivatives, which this FMU does not provide.

use super::super::guard::{input_array, output_array};
use super::{guarded, unsupported};
use crate::fmi2_types::Status;
use crate::fmi3_state_machine::Fmi3Function;
use crate::fmi3_types::{fmi3Float64, fmi3Instance, fmi3Int32, fmi3ValueReference, Fmi3Status};
use crate::fmu_error::FmuError;

/// Every variable is a scalar: a seed per known (directional) or unknown (adjoint), and so on.
fn check_lengths(what: &str, n: usize, per: &str, expected: usize) -> Result<(), FmuError> {
    if n != expected {
        return Err(FmuError::new(format!(
            "{what} = {n}, but every variable is a scalar: one per {per} ({expected})"
        )));
    }
    Ok(())
}

/// sensitivity = J seed, J_ij = ∂unknown_i/∂known_j (the force outputs by body.ax, body.ay: −M).
///
/// # Safety
/// `instance` must be NULL or a live instance; each array must hold its count's elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const fmi3ValueReference,
    n_knowns: usize,
    seed: *const fmi3Float64,
    n_seed: usize,
    sensitivity: *mut fmi3Float64,
    n_sensitivity: usize,
) -> Fmi3Status {
    guarded(instance, Fmi3Function::GetDirectionalDerivative, |i| {
        check_lengths("nSeed", n_seed, "known", n_knowns)?;
        check_lengths("nSensitivity", n_sensitivity, "unknown", n_unknowns)?;
        // SAFETY: each array holds its count's elements, by the caller's contract.
        let (unknowns, knowns, seed, sensitivity) = unsafe {
            (
                input_array(unknowns, n_unknowns, "unknowns")?,
                input_array(knowns, n_knowns, "knowns")?,
                input_array(seed, n_seed, "seed")?,
                output_array(sensitivity, n_sensitivity, "sensitivity")?,
            )
        };
        i.directional_derivative(unknowns, knowns, seed, sensitivity)?;
        Ok(Status::Ok)
    })
}

/// sensitivity = Jᵀ seed, the seed over the unknowns, the sensitivity over the knowns.
///
/// # Safety
/// `instance` must be NULL or a live instance; each array must hold its count's elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetAdjointDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const fmi3ValueReference,
    n_knowns: usize,
    seed: *const fmi3Float64,
    n_seed: usize,
    sensitivity: *mut fmi3Float64,
    n_sensitivity: usize,
) -> Fmi3Status {
    guarded(instance, Fmi3Function::GetAdjointDerivative, |i| {
        check_lengths("nSeed", n_seed, "unknown", n_unknowns)?;
        check_lengths("nSensitivity", n_sensitivity, "known", n_knowns)?;
        // SAFETY: each array holds its count's elements, by the caller's contract.
        let (unknowns, knowns, seed, sensitivity) = unsafe {
            (
                input_array(unknowns, n_unknowns, "unknowns")?,
                input_array(knowns, n_knowns, "knowns")?,
                input_array(seed, n_seed, "seed")?,
                output_array(sensitivity, n_sensitivity, "sensitivity")?,
            )
        };
        i.adjoint_derivative(unknowns, knowns, seed, sensitivity)?;
        Ok(Status::Ok)
    })
}

/// Not provided (`maxOutputDerivativeOrder = 0`): logged, `fmi3Error`.
///
/// # Safety
/// `instance` must be NULL or a live instance; no array is read or written.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetOutputDerivatives(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    orders: *const fmi3Int32,
    values: *mut fmi3Float64,
    n_values: usize,
) -> Fmi3Status {
    let _ = (
        value_references,
        n_value_references,
        orders,
        values,
        n_values,
    );
    unsupported(
        instance,
        "fmi3GetOutputDerivatives",
        "output derivatives are not provided (maxOutputDerivativeOrder = 0)",
    )
}
