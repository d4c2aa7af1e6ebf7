//! The common functions of the life cycle: version, logging, freeing, initialization, termination, reset.

use super::super::guard::instance_of;
use super::super::life_cycle::set_debug_logging;
use super::guarded;
use crate::fmi2_types::Status;
use crate::fmi3_state_machine::{fmi3_state_name, Fmi3Function};
use crate::fmi3_types::{
    fmi3Boolean, fmi3Float64, fmi3Instance, fmi3String, Fmi3Status, FMI3_FALSE,
};
use crate::instance::Instance;
use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// `"3.0"`.
#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// Switches log categories on or off: all of them when `nCategories` is 0, else the ones named.
///
/// # Safety
/// `instance` must be NULL or a live instance; `categories` must point to `nCategories` C strings.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    logging_on: fmi3Boolean,
    n_categories: usize,
    categories: *const fmi3String,
) -> Fmi3Status {
    guarded(instance, Fmi3Function::SetDebugLogging, |i| {
        // SAFETY: nCategories C strings by the caller's contract.
        unsafe { set_debug_logging(i, logging_on != FMI3_FALSE, n_categories, categories) }
    })
}

/// Frees the instance, its simulation (joining its threads) and its saved states. NULL is ignored.
///
/// # Safety
/// `instance` must be NULL or a live instance not yet freed; it must not be used afterwards.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    if instance.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let function = Fmi3Function::FreeInstance;
        let Some(i) = instance_of(instance, function) else {
            return;
        };
        if !function.allowed_in(i.state) {
            i.logger.error(&format!(
                "fmi3FreeInstance: illegal call sequence: not allowed in the `{}` state",
                fmi3_state_name(i.state)
            ));
            return;
        }
        i.logger.event("freed");
        // SAFETY: `instance` came from Box::into_raw in fmi3InstantiateCoSimulation and the importer frees
        // it once; the reference `i` is not used after this.
        drop(unsafe { Box::from_raw(instance as *mut Instance) });
    }));
}

/// Records the start time (the solver's t = 0) and the optional stop time (the tolerance is not used),
/// and enters Initialization Mode.
///
/// # Safety
/// `instance` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    tolerance_defined: fmi3Boolean,
    tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> Fmi3Status {
    let _ = (tolerance_defined, tolerance);
    guarded(instance, Fmi3Function::EnterInitializationMode, |i| {
        let stop = (stop_time_defined != FMI3_FALSE).then_some(stop_time);
        i.enter_fmi3_initialization_mode(start_time, stop)?;
        Ok(Status::Ok)
    })
}

/// Builds the scene from the parameters and lays out the fluid around the body where the inputs put it;
/// the instance is then in Step Mode.
///
/// # Safety
/// `instance` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> Fmi3Status {
    guarded(instance, Fmi3Function::ExitInitializationMode, |i| {
        i.exit_initialization_mode()?;
        Ok(Status::Ok)
    })
}

/// # Safety
/// `instance` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> Fmi3Status {
    guarded(instance, Fmi3Function::Terminate, |i| {
        i.terminate();
        Ok(Status::Ok)
    })
}

/// Back to the instantiated state with the start values; saved FMU states stay valid.
///
/// # Safety
/// `instance` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> Fmi3Status {
    guarded(instance, Fmi3Function::Reset, |i| {
        i.reset();
        Ok(Status::Ok)
    })
}
