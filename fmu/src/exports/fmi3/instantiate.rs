//! Creating instances: Co-Simulation, the one interface this FMU implements; Model Exchange and Scheduled
//! Execution are refused with the reason logged.

use super::super::guard::{input_array, panic_message};
use super::super::life_cycle::optional_str;
use crate::fmi3_types::{
    fmi3Boolean, fmi3Instance, fmi3InstanceEnvironment, fmi3String, fmi3ValueReference,
    ClockUpdateCallback, IntermediateUpdateCallback, LockPreemptionCallback, LogMessageCallback,
    UnlockPreemptionCallback, FMI3_FALSE,
};
use crate::fmu_error::FmuError;
use crate::instance::{Fmi3Options, Instance};
use crate::logger::Logger;
use crate::model_description_fmi3::instantiation_token as this_token;
use crate::variables::{Causality, Var};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

/// What `fmi3InstantiateCoSimulation` was given, read from C.
struct Request<'a> {
    name: String,
    token: Option<std::borrow::Cow<'a, str>>,
    event_mode_used: bool,
    required: &'a [fmi3ValueReference],
}

/// Refuses a request this FMU cannot serve, with the reason.
fn check(request: &Request) -> Result<(), FmuError> {
    if request.name.is_empty() {
        return Err(FmuError::new("instanceName is NULL or empty"));
    }
    let ours = this_token();
    match request.token.as_deref() {
        Some(t) if t == ours => {}
        Some(t) => {
            return Err(FmuError::new(format!(
                "instantiationToken mismatch: the importer expects {t}, this binary is {ours}; \
                 modelDescription.xml and binaries/x86_64-linux/plunge.so come from different builds"
            )))
        }
        None => {
            return Err(FmuError::new(format!(
                "instantiationToken is NULL; this binary is {ours}"
            )))
        }
    }
    if request.event_mode_used {
        return Err(FmuError::new(
            "eventModeUsed = true, but this FMU has no Event Mode (hasEventMode = false); instantiate \
             with eventModeUsed = false (early return at the body's contact with the water needs no events)",
        ));
    }
    for &vr in request.required {
        let output =
            Var::from_value_reference(vr).is_some_and(|v| v.spec().causality == Causality::Output);
        if !output {
            return Err(FmuError::new(format!(
                "requiredIntermediateVariables: value reference {vr} is not an output; only outputs can be \
                 read in an intermediate update"
            )));
        }
    }
    Ok(())
}

/// Creates a Co-Simulation instance, or returns NULL after logging why (wrong token, `eventModeUsed`,
/// missing name). The strings are copied; none of the arguments need outlive the call except the
/// callbacks and `instanceEnvironment`, which the importer keeps valid until `fmi3FreeInstance`.
///
/// # Safety
/// The strings must be NULL or NUL-terminated; `requiredIntermediateVariables` must point to
/// `nRequiredIntermediateVariables` value references; the callbacks must be NULL or have the standard's
/// signatures.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    early_return_allowed: fmi3Boolean,
    required_intermediate_variables: *const fmi3ValueReference,
    n_required_intermediate_variables: usize,
    instance_environment: fmi3InstanceEnvironment,
    log_message: LogMessageCallback,
    intermediate_update: IntermediateUpdateCallback,
) -> fmi3Instance {
    let _ = visible;
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: C strings by the caller's contract.
        let (name, token, resources) = unsafe {
            (
                optional_str(instance_name),
                optional_str(instantiation_token),
                optional_str(resource_path),
            )
        };
        let name = name.map(|n| n.into_owned()).unwrap_or_default();
        let refuse = |why: FmuError| {
            Logger::fmi3(log_message, instance_environment, &name, true)
                .error(&format!("fmi3InstantiateCoSimulation: {why}"));
            ptr::null_mut()
        };
        // SAFETY: n_required_intermediate_variables elements by the caller's contract.
        let required = match unsafe {
            input_array(
                required_intermediate_variables,
                n_required_intermediate_variables,
                "requiredIntermediateVariables",
            )
        } {
            Ok(required) => required,
            Err(e) => return refuse(e),
        };
        let request = Request {
            name: name.clone(),
            token,
            event_mode_used: event_mode_used != FMI3_FALSE,
            required,
        };
        if let Err(e) = check(&request) {
            return refuse(e);
        }
        let logger = Logger::fmi3(
            log_message,
            instance_environment,
            &name,
            logging_on != FMI3_FALSE,
        );
        let options = Fmi3Options {
            early_return_allowed: early_return_allowed != FMI3_FALSE,
            intermediate_update,
            environment: instance_environment as usize,
        };
        let instance = Instance::new_fmi3(logger, resources.as_deref(), options);
        instance.logger.event(&format!(
            "instantiated `{name}` (FMI 3.0 Co-Simulation, early return {}, intermediate updates {}), \
             resources {}",
            if options.early_return_allowed { "allowed" } else { "not allowed" },
            if intermediate_update.is_some() { "on" } else { "off" },
            resources.as_deref().unwrap_or("(none)")
        ));
        let raw = Box::into_raw(Box::new(instance));
        let tag = ((raw as usize >> 4) & 0xFFFF_FFFF) << 32;
        // SAFETY: `raw` was just made from a Box and nothing else refers to it yet.
        unsafe { (*raw).set_snapshot_tag(tag) };
        raw as fmi3Instance
    }));
    outcome.unwrap_or_else(|panic| {
        eprintln!(
            "plunge FMU: fmi3InstantiateCoSimulation: internal error: {}",
            panic_message(panic.as_ref())
        );
        ptr::null_mut()
    })
}

/// Logs why an interface other than Co-Simulation is refused, and returns NULL.
fn refuse_interface(
    function: &str,
    log_message: LogMessageCallback,
    environment: fmi3InstanceEnvironment,
    instance_name: fmi3String,
) -> fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: a C string or NULL by the caller's contract.
        let name = unsafe { optional_str(instance_name) }.map(|n| n.into_owned());
        Logger::fmi3(log_message, environment, &name.unwrap_or_default(), true).error(&format!(
            "{function}: this FMU implements Co-Simulation only (modelDescription.xml has a CoSimulation \
             element and no other); use fmi3InstantiateCoSimulation"
        ));
    }));
    ptr::null_mut()
}

/// Refused: Co-Simulation only. Logs the reason and returns NULL.
///
/// # Safety
/// `instanceName` must be NULL or NUL-terminated; `logMessage` NULL or the standard's callback.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: LogMessageCallback,
) -> fmi3Instance {
    let _ = (instantiation_token, resource_path, visible, logging_on);
    refuse_interface(
        "fmi3InstantiateModelExchange",
        log_message,
        instance_environment,
        instance_name,
    )
}

/// Refused: Co-Simulation only. Logs the reason and returns NULL.
///
/// # Safety
/// `instanceName` must be NULL or NUL-terminated; `logMessage` NULL or the standard's callback.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: LogMessageCallback,
    clock_update: ClockUpdateCallback,
    lock_preemption: LockPreemptionCallback,
    unlock_preemption: UnlockPreemptionCallback,
) -> fmi3Instance {
    let _ = (instantiation_token, resource_path, visible, logging_on);
    let _ = (clock_update, lock_preemption, unlock_preemption);
    refuse_interface(
        "fmi3InstantiateScheduledExecution",
        log_message,
        instance_environment,
        instance_name,
    )
}
