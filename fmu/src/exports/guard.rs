//! The one guarded body every exported function runs in: panic boundary, NULL check, state mask, and the
//! mapping of a result to a status with a log message.

use crate::fmi2_types::{fmi2Component, Status};
use crate::fmu_error::FmuError;
use crate::instance::Instance;
use crate::state_machine::{FmiFunction, MachineState};
use std::any::Any;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Runs `body` on the instance behind `c` if `function` may be called in its state.
///
/// * `c` NULL: `fmi2Error`, with a line on stderr (there is no logger to tell).
/// * illegal call sequence: `fmi2Error` and a message; the instance's state is unchanged.
/// * `body` fails: the message is logged (`logStatusError`), the instance enters the error state (from
///   which `fmi2SetFMUstate`, `fmi2Reset` or `fmi2FreeInstance` lead on), `fmi2Error` is returned;
///   a call of an unsupported function leaves the state as it was.
/// * `body` panics: the same, with the panic's message; the panic never reaches the importer.
pub fn with_instance(
    c: fmi2Component,
    function: FmiFunction,
    body: impl FnOnce(&mut Instance) -> Result<Status, FmuError>,
) -> Status {
    catch_unwind(AssertUnwindSafe(|| {
        let Some(instance) = instance_of(c, function) else {
            return Status::Error;
        };
        if !function.allowed_in(instance.state) {
            instance.logger.error(&format!(
                "{}: illegal call sequence: not allowed in the `{}` state",
                function.name(),
                instance.state
            ));
            return Status::Error;
        }
        match catch_unwind(AssertUnwindSafe(|| body(&mut *instance))) {
            Ok(Ok(status)) => status,
            Ok(Err(e)) => {
                instance.logger.error(&format!("{}: {e}", function.name()));
                if !e.unsupported {
                    instance.state = MachineState::Error;
                }
                Status::Error
            }
            Err(panic) => {
                instance.logger.error(&format!(
                    "{}: internal error (please report): {}",
                    function.name(),
                    panic_message(panic.as_ref())
                ));
                instance.state = MachineState::Error;
                Status::Error
            }
        }
    }))
    .unwrap_or(Status::Error)
}

/// The instance behind a handle, or `None` (reported on stderr) for NULL.
pub fn instance_of<'a>(c: fmi2Component, function: FmiFunction) -> Option<&'a mut Instance> {
    if c.is_null() {
        eprintln!(
            "plunge FMU: {} called with a NULL instance",
            function.name()
        );
        return None;
    }
    // SAFETY: by the FMI contract a non-NULL fmi2Component is a pointer this library returned from
    // fmi2Instantiate (a leaked Box<Instance>) and has not freed, and an importer calls one instance from
    // one thread at a time, so this is the only reference while the call lasts.
    Some(unsafe { &mut *(c as *mut Instance) })
}

/// The text of a panic payload.
pub fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic without a message".to_string()
    }
}

/// A slice from a C array, with the NULL checks: an empty slice for n = 0, an error for a NULL pointer.
///
/// # Safety
/// If `n > 0` and `ptr` is not NULL, `ptr` must point to `n` initialized values that stay valid and
/// unaliased by writes for the returned lifetime.
pub unsafe fn input_array<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], FmuError> {
    if n == 0 {
        return Ok(&[]);
    }
    check_array::<T>(ptr.is_null(), n, what)?;
    // SAFETY: non-NULL, and the caller guarantees n valid elements.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// A mutable slice from a C output array, with the same checks as [`input_array`].
///
/// # Safety
/// If `n > 0` and `ptr` is not NULL, `ptr` must point to `n` writable values, not aliased for the
/// returned lifetime.
pub unsafe fn output_array<'a, T>(
    ptr: *mut T,
    n: usize,
    what: &str,
) -> Result<&'a mut [T], FmuError> {
    if n == 0 {
        return Ok(&mut []);
    }
    check_array::<T>(ptr.is_null(), n, what)?;
    // SAFETY: non-NULL, and the caller guarantees n writable elements.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// Refuses a NULL array and a count no array can have: more bytes than `isize::MAX` (a negative
/// number cast to `size_t`, say), which `std::slice::from_raw_parts` must never be given.
fn check_array<T>(is_null: bool, n: usize, what: &str) -> Result<(), FmuError> {
    if is_null {
        return Err(FmuError::new(format!(
            "{what} is NULL but {n} values were announced"
        )));
    }
    let largest = isize::MAX as usize / std::mem::size_of::<T>().max(1);
    if n > largest {
        return Err(FmuError::new(format!(
            "{what}: {n} values announced, more than any array can hold (a negative count cast to size_t?)"
        )));
    }
    Ok(())
}
