//! The modes this FMU does not have: Event Mode (`hasEventMode = false`; instantiation refuses
//! `eventModeUsed = true`, so Step Mode is never left for it), Configuration Mode (no structural
//! parameters), and the discrete-state updates of Event Mode. Each is logged and returns `fmi3Error`,
//! leaving the instance's state as it was.

use super::unsupported;
use crate::fmi3_types::{fmi3Boolean, fmi3Float64, fmi3Instance, Fmi3Status};

const NO_EVENT_MODE: &str = "this FMU has no Event Mode (hasEventMode = false): it has no events, \
                             and steps straight from initialization into Step Mode";
const NO_CONFIGURATION_MODE: &str =
    "this FMU has no structural parameters, so there is no Configuration Mode";

/// # Safety
/// `instance` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> Fmi3Status {
    unsupported(instance, "fmi3EnterEventMode", NO_EVENT_MODE)
}

/// # Safety
/// `instance` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> Fmi3Status {
    unsupported(instance, "fmi3EnterStepMode", NO_EVENT_MODE)
}

/// # Safety
/// `instance` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> Fmi3Status {
    unsupported(
        instance,
        "fmi3EnterConfigurationMode",
        NO_CONFIGURATION_MODE,
    )
}

/// # Safety
/// `instance` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> Fmi3Status {
    unsupported(instance, "fmi3ExitConfigurationMode", NO_CONFIGURATION_MODE)
}

/// # Safety
/// `instance` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> Fmi3Status {
    unsupported(instance, "fmi3EvaluateDiscreteStates", NO_EVENT_MODE)
}

/// # Safety
/// `instance` must be NULL or a live instance; the out-pointers are not written.
#[no_mangle]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: fmi3Instance,
    discrete_states_need_update: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    nominals_of_continuous_states_changed: *mut fmi3Boolean,
    values_of_continuous_states_changed: *mut fmi3Boolean,
    next_event_time_defined: *mut fmi3Boolean,
    next_event_time: *mut fmi3Float64,
) -> Fmi3Status {
    let _ = (discrete_states_need_update, terminate_simulation);
    let _ = (
        nominals_of_continuous_states_changed,
        values_of_continuous_states_changed,
    );
    let _ = (next_event_time_defined, next_event_time);
    unsupported(instance, "fmi3UpdateDiscreteStates", NO_EVENT_MODE)
}
