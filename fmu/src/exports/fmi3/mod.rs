//! Every `fmi3*` function of FMI 3.0 Co-Simulation, each a thin call through the same guard as FMI 2's
//! (`exports/guard.rs`: panic boundary, NULL checks, the call sequence of `fmi3_state_machine`, the
//! status mapped to `fmi3Status`) into [`crate::instance`]. One concept a file.

pub mod absent_types;
pub mod clocks;
pub mod dependencies;
pub mod derivatives;
pub mod do_step;
pub mod fmu_state;
pub mod instantiate;
pub mod life_cycle;
pub mod model_exchange;
pub mod modes;
pub mod variable_access;

use super::guard::{with_handle, with_instance, InstanceHandle};
use crate::fmi2_types::Status;
use crate::fmi3_state_machine::Fmi3Function;
use crate::fmi3_types::{fmi3Instance, Fmi3Status};
use crate::fmu_error::FmuError;
use crate::instance::Instance;

/// Runs `body` on the instance through the guard, as an FMI 3 call.
fn guarded(
    instance: fmi3Instance,
    function: Fmi3Function,
    body: impl FnOnce(&mut Instance) -> Result<Status, FmuError>,
) -> Fmi3Status {
    Fmi3Status::from(with_instance(instance, function, body))
}

/// [`guarded`] for a body that calls back into the importer between borrows of the instance.
fn guarded_handle(
    instance: fmi3Instance,
    function: Fmi3Function,
    body: impl FnOnce(InstanceHandle) -> Result<Status, FmuError>,
) -> Fmi3Status {
    Fmi3Status::from(with_handle(instance, function, body))
}

/// A function of a feature this FMU does not have: logged, `fmi3Error`, the state unchanged.
fn unsupported(instance: fmi3Instance, name: &'static str, why: &str) -> Fmi3Status {
    guarded(instance, Fmi3Function::Unsupported(name), |_| {
        Err(FmuError::unsupported(why.to_string()))
    })
}

/// Every variable is a scalar, so each value reference has exactly one value.
fn check_scalar_counts(n_value_references: usize, n_values: usize) -> Result<(), FmuError> {
    if n_value_references != n_values {
        return Err(FmuError::new(format!(
            "nValues = {n_values} but nValueReferences = {n_value_references}: every variable of this FMU \
             is a scalar, one value each"
        )));
    }
    Ok(())
}

/// The value behind an out-pointer, or an error for NULL.
///
/// # Safety
/// A non-NULL `ptr` must point to a writable, unaliased `T` for the returned lifetime.
unsafe fn out_pointer<'a, T>(ptr: *mut T, what: &str) -> Result<&'a mut T, FmuError> {
    // SAFETY: non-NULL pointers are valid and unaliased by the caller's contract.
    unsafe { ptr.as_mut() }.ok_or_else(|| FmuError::new(format!("{what} is NULL")))
}
