//! The one guarded body every exported function runs in: panic boundary, NULL check, state mask, and the
//! mapping of a result to a status with a log message.

use crate::fmi2_types::{fmi2Component, Status};
use crate::fmi3_state_machine::{fmi3_state_name, Fmi3Function};
use crate::fmu_error::FmuError;
use crate::instance::Instance;
use crate::state_machine::{FmiFunction, MachineState};
use std::any::Any;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// What the guard needs of a function: its name, and whether the call sequence allows it in a state.
/// FMI 2's `FmiFunction` and FMI 3's `Fmi3Function` both are.
pub trait CallSequence: Copy {
    fn name(self) -> &'static str;
    fn allowed_in(self, state: MachineState) -> bool;
    /// The state as this function's standard names it, for messages.
    fn state_name(self, state: MachineState) -> String;
}

impl CallSequence for FmiFunction {
    fn name(self) -> &'static str {
        FmiFunction::name(self)
    }
    fn allowed_in(self, state: MachineState) -> bool {
        FmiFunction::allowed_in(self, state)
    }
    fn state_name(self, state: MachineState) -> String {
        state.to_string()
    }
}

impl CallSequence for Fmi3Function {
    fn name(self) -> &'static str {
        Fmi3Function::name(self)
    }
    fn allowed_in(self, state: MachineState) -> bool {
        Fmi3Function::allowed_in(self, state)
    }
    fn state_name(self, state: MachineState) -> String {
        fmi3_state_name(state).to_string()
    }
}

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
    function: impl CallSequence,
    body: impl FnOnce(&mut Instance) -> Result<Status, FmuError>,
) -> Status {
    with_handle(c, function, |handle| handle.with(body))
}

/// [`with_instance`] for a body that must let go of the instance while it calls back into the importer
/// (`fmi3DoStep`'s intermediate updates, during which the importer reads outputs through this library):
/// the body gets the handle and borrows the instance only for the stretches between callbacks.
pub fn with_handle(
    c: fmi2Component,
    function: impl CallSequence,
    body: impl FnOnce(InstanceHandle) -> Result<Status, FmuError>,
) -> Status {
    catch_unwind(AssertUnwindSafe(|| {
        let Some(handle) = InstanceHandle::new(c, function.name()) else {
            return Status::Error;
        };
        let allowed = handle.with(|instance| {
            let allowed = function.allowed_in(instance.state);
            if !allowed {
                instance.logger.error(&format!(
                    "{}: illegal call sequence: not allowed in the `{}` state",
                    function.name(),
                    function.state_name(instance.state)
                ));
            }
            allowed
        });
        if !allowed {
            return Status::Error;
        }
        let outcome = catch_unwind(AssertUnwindSafe(|| body(handle)));
        handle.with(|instance| match outcome {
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
        })
    }))
    .unwrap_or(Status::Error)
}

/// A live, non-NULL instance pointer, borrowed as `&mut Instance` one closure at a time.
#[derive(Clone, Copy)]
pub struct InstanceHandle(*mut Instance);

impl InstanceHandle {
    /// The handle of `c`, or `None` (reported on stderr) for NULL.
    fn new(c: fmi2Component, function: &str) -> Option<InstanceHandle> {
        if c.is_null() {
            eprintln!("plunge FMU: {function} called with a NULL instance");
            return None;
        }
        Some(InstanceHandle(c as *mut Instance))
    }

    /// Runs `f` on the instance. `f` must not call into the importer (whose callbacks may call this
    /// library on the same instance): the borrow lasts exactly as long as `f`.
    pub fn with<R>(&self, f: impl FnOnce(&mut Instance) -> R) -> R {
        // SAFETY: by the FMI contract a non-NULL instance pointer is one this library returned from an
        // instantiate function (a leaked Box<Instance>) and has not freed, and an importer calls one
        // instance from one thread at a time. Borrows made here never overlap: `with` is not called
        // inside `f`, and callbacks into the importer (which may re-enter the library on this instance)
        // are made only between calls of `with`, so this is the only reference while `f` runs.
        f(unsafe { &mut *self.0 })
    }
}

/// The instance behind a handle, or `None` (reported on stderr) for NULL.
pub fn instance_of<'a>(c: fmi2Component, function: impl CallSequence) -> Option<&'a mut Instance> {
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
