//! The Model Exchange functions, exported because importers resolve every FMI 3 function at load
//! (fmpy does); this FMU is Co-Simulation only, so each is an error that says so (the state unchanged).

use super::unsupported;
use crate::fmi3_types::{fmi3Boolean, fmi3Float64, fmi3Instance, Fmi3Status};

const CO_SIMULATION_ONLY: &str =
    "this FMU implements Co-Simulation only: there is no Model Exchange interface";

/// # Safety
/// `instance` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> Fmi3Status {
    unsupported(instance, "fmi3EnterContinuousTimeMode", CO_SIMULATION_ONLY)
}

/// # Safety
/// `instance` must be NULL or a live instance; the out-pointers are not written.
#[no_mangle]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    instance: fmi3Instance,
    no_set_fmu_state_prior_to_current_point: fmi3Boolean,
    enter_event_mode: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
) -> Fmi3Status {
    let _ = (
        no_set_fmu_state_prior_to_current_point,
        enter_event_mode,
        terminate_simulation,
    );
    unsupported(instance, "fmi3CompletedIntegratorStep", CO_SIMULATION_ONLY)
}

/// # Safety
/// `instance` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetTime(instance: fmi3Instance, time: fmi3Float64) -> Fmi3Status {
    let _ = time;
    unsupported(instance, "fmi3SetTime", CO_SIMULATION_ONLY)
}

/// # Safety
/// `instance` must be NULL or a live instance; the array is not read.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetContinuousStates(
    instance: fmi3Instance,
    continuous_states: *const fmi3Float64,
    n_continuous_states: usize,
) -> Fmi3Status {
    let _ = (continuous_states, n_continuous_states);
    unsupported(instance, "fmi3SetContinuousStates", CO_SIMULATION_ONLY)
}

/// # Safety
/// `instance` must be NULL or a live instance; the array is not written.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
    instance: fmi3Instance,
    derivatives: *mut fmi3Float64,
    n_continuous_states: usize,
) -> Fmi3Status {
    let _ = (derivatives, n_continuous_states);
    unsupported(
        instance,
        "fmi3GetContinuousStateDerivatives",
        CO_SIMULATION_ONLY,
    )
}

/// # Safety
/// `instance` must be NULL or a live instance; the array is not written.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetEventIndicators(
    instance: fmi3Instance,
    event_indicators: *mut fmi3Float64,
    n_event_indicators: usize,
) -> Fmi3Status {
    let _ = (event_indicators, n_event_indicators);
    unsupported(instance, "fmi3GetEventIndicators", CO_SIMULATION_ONLY)
}

/// # Safety
/// `instance` must be NULL or a live instance; the array is not written.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetContinuousStates(
    instance: fmi3Instance,
    continuous_states: *mut fmi3Float64,
    n_continuous_states: usize,
) -> Fmi3Status {
    let _ = (continuous_states, n_continuous_states);
    unsupported(instance, "fmi3GetContinuousStates", CO_SIMULATION_ONLY)
}

/// # Safety
/// `instance` must be NULL or a live instance; the array is not written.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
    instance: fmi3Instance,
    nominals: *mut fmi3Float64,
    n_continuous_states: usize,
) -> Fmi3Status {
    let _ = (nominals, n_continuous_states);
    unsupported(
        instance,
        "fmi3GetNominalsOfContinuousStates",
        CO_SIMULATION_ONLY,
    )
}

/// # Safety
/// `instance` must be NULL or a live instance; the out-pointer is not written.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
    instance: fmi3Instance,
    n_event_indicators: *mut usize,
) -> Fmi3Status {
    let _ = n_event_indicators;
    unsupported(
        instance,
        "fmi3GetNumberOfEventIndicators",
        CO_SIMULATION_ONLY,
    )
}

/// # Safety
/// `instance` must be NULL or a live instance; the out-pointer is not written.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
    instance: fmi3Instance,
    n_continuous_states: *mut usize,
) -> Fmi3Status {
    let _ = n_continuous_states;
    unsupported(
        instance,
        "fmi3GetNumberOfContinuousStates",
        CO_SIMULATION_ONLY,
    )
}
