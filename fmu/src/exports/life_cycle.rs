//! Common functions of the life cycle: platform and version, instantiation and freeing, logging,
//! experiment setup, initialization, termination and reset.

use super::guard::{instance_of, panic_message, with_instance};
use crate::fmi2_types::{
    fmi2Boolean, fmi2Component, fmi2Real, fmi2String, fmi2Type, CallbackFunctions, Status,
    FMI2_CO_SIMULATION, FMI2_FALSE,
};
use crate::fmu_error::FmuError;
use crate::instance::Instance;
use crate::logger::Logger;
use crate::model_description::guid;
use crate::state_machine::FmiFunction;
use crate::variables::LogCategory;
use std::ffi::CStr;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

/// Reads a C string argument that may be NULL.
///
/// # Safety
/// A non-NULL `s` must point to a NUL-terminated string valid for the call.
pub(crate) unsafe fn optional_str<'a>(s: fmi2String) -> Option<std::borrow::Cow<'a, str>> {
    if s.is_null() {
        None
    } else {
        // SAFETY: non-NULL and NUL-terminated by the caller's contract (FMI strings are C strings).
        Some(unsafe { CStr::from_ptr(s) }.to_string_lossy())
    }
}

/// `"default"`: the standard's platform types.
#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> fmi2String {
    c"default".as_ptr()
}

/// `"2.0"`.
#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> fmi2String {
    c"2.0".as_ptr()
}

/// Creates a Co-Simulation instance, or returns NULL after logging why (wrong type, GUID mismatch,
/// missing arguments). The callbacks struct and the strings are copied; none of them need outlive the call.
///
/// # Safety
/// The strings must be NULL or NUL-terminated; `functions` must be NULL or point to an
/// `fmi2CallbackFunctions` whose non-NULL function pointers have the standard's signatures.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const CallbackFunctions,
    visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let _ = visible;
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            eprintln!("plunge FMU: fmi2Instantiate called without callback functions (NULL)");
            return ptr::null_mut();
        }
        // SAFETY: non-NULL, and points to the importer's struct by the caller's contract; copied here
        // because the importer need not keep it alive after the call.
        let callbacks = unsafe { *functions };
        // SAFETY: C strings by the caller's contract.
        let (name, given_guid, resources) = unsafe {
            (
                optional_str(instance_name),
                optional_str(fmu_guid),
                optional_str(fmu_resource_location),
            )
        };
        let name = name.map(|n| n.into_owned()).unwrap_or_default();
        let refuse = |why: String| {
            Logger::new(callbacks, &name, true).error(&format!("fmi2Instantiate: {why}"));
            ptr::null_mut()
        };
        if name.is_empty() {
            return refuse("instanceName is NULL or empty".to_string());
        }
        if fmu_type != FMI2_CO_SIMULATION {
            return refuse(format!(
                "fmuType = {fmu_type}: this FMU supports Co-Simulation only (fmi2CoSimulation = 1)"
            ));
        }
        let ours = guid();
        match given_guid.as_deref() {
            Some(g) if g == ours => {}
            Some(g) => {
                return refuse(format!(
                    "GUID mismatch: the importer expects {g}, this binary is {ours}; modelDescription.xml \
                     and binaries/linux64/plunge.so come from different builds"
                ))
            }
            None => return refuse(format!("fmuGUID is NULL; this binary is {ours}")),
        }
        let instance = Instance::new(
            &name,
            resources.as_deref(),
            callbacks,
            logging_on != FMI2_FALSE,
        );
        instance.logger.event(&format!(
            "instantiated `{name}`, resources {}",
            resources.as_deref().unwrap_or("(none)")
        ));
        let raw = Box::into_raw(Box::new(instance));
        let tag = ((raw as usize >> 4) & 0xFFFF_FFFF) << 32;
        // SAFETY: `raw` was just made from a Box and nothing else refers to it yet.
        unsafe { (*raw).set_snapshot_tag(tag) };
        raw as fmi2Component
    }));
    outcome.unwrap_or_else(|panic| {
        eprintln!(
            "plunge FMU: fmi2Instantiate: internal error: {}",
            panic_message(panic.as_ref())
        );
        ptr::null_mut()
    })
}

/// Frees the instance, its simulation (joining its threads) and its saved states. NULL is ignored.
///
/// # Safety
/// `c` must be NULL or an instance from `fmi2Instantiate` not yet freed; it must not be used afterwards.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let Some(instance) = instance_of(c, FmiFunction::FreeInstance) else {
            return;
        };
        if !FmiFunction::FreeInstance.allowed_in(instance.state) {
            instance.logger.error(&format!(
                "fmi2FreeInstance: illegal call sequence: not allowed in the `{}` state",
                instance.state
            ));
            return;
        }
        instance.logger.event("freed");
        // SAFETY: `c` came from Box::into_raw in fmi2Instantiate and the importer frees it once.
        drop(unsafe { Box::from_raw(c as *mut Instance) });
    }));
}

/// Switches log categories on or off: all of them when `nCategories` is 0, else the ones named.
///
/// # Safety
/// `c` must be NULL or a live instance; `categories` must point to `n_categories` C strings.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> Status {
    with_instance(c, FmiFunction::SetDebugLogging, |instance| {
        // SAFETY: n_categories C strings by the caller's contract.
        unsafe { set_debug_logging(instance, logging_on != FMI2_FALSE, n_categories, categories) }
    })
}

/// The body of `fmi2SetDebugLogging` and `fmi3SetDebugLogging`: every category when there are none, else
/// the ones named.
///
/// # Safety
/// `categories` must point to `n_categories` C strings (NULL or NUL-terminated).
pub(crate) unsafe fn set_debug_logging(
    instance: &mut Instance,
    on: bool,
    n_categories: usize,
    categories: *const fmi2String,
) -> Result<Status, FmuError> {
    // SAFETY: n_categories pointers by the caller's contract.
    let names = unsafe { super::guard::input_array(categories, n_categories, "categories") }?;
    if names.is_empty() {
        instance.logger.set_all(on);
        return Ok(Status::Ok);
    }
    for &name in names {
        // SAFETY: each entry is a C string by the caller's contract.
        let name = unsafe { optional_str(name) }
            .ok_or_else(|| FmuError::new("a category name is NULL"))?;
        let category = LogCategory::from_name(&name).ok_or_else(|| {
            let known: Vec<&str> = LogCategory::ALL.iter().map(|c| c.name()).collect();
            FmuError::new(format!(
                "unknown log category `{name}`; the categories are {}",
                known.join(", ")
            ))
        })?;
        instance.logger.set(category, on);
    }
    Ok(Status::Ok)
}

/// Records the start time (the solver's t = 0) and the optional stop time; the tolerance is not used.
///
/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> Status {
    let _ = (tolerance_defined, tolerance);
    with_instance(c, FmiFunction::SetupExperiment, |instance| {
        let stop = (stop_time_defined != FMI2_FALSE).then_some(stop_time);
        instance.setup_experiment(start_time, stop)?;
        Ok(Status::Ok)
    })
}

/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> Status {
    with_instance(c, FmiFunction::EnterInitializationMode, |instance| {
        instance.enter_initialization_mode();
        Ok(Status::Ok)
    })
}

/// Builds the scene from the parameters and lays out the fluid around the body where the inputs put it.
///
/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> Status {
    with_instance(c, FmiFunction::ExitInitializationMode, |instance| {
        instance.exit_initialization_mode()?;
        Ok(Status::Ok)
    })
}

/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> Status {
    with_instance(c, FmiFunction::Terminate, |instance| {
        instance.terminate();
        Ok(Status::Ok)
    })
}

/// Back to the instantiated state with the start values; saved FMU states stay valid.
///
/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> Status {
    with_instance(c, FmiFunction::Reset, |instance| {
        instance.reset();
        Ok(Status::Ok)
    })
}
