//! `fmi3DoStep`: a communication step, with the importer's intermediate updates after each sub-step and
//! the early return at the body's contact with the water.
//!
//! The sub-steps are `Simulation::advance_to`'s (bit for bit the FMI 2 step's when nothing stops them).
//! After each one:
//! * with `intermediateUpdate` given, the sub-step's outputs are published, the instance enters
//!   Intermediate Update Mode and the callback runs (the importer may read outputs with `fmi3Get*`);
//!   `earlyReturnRequested` ends the step at that sub-step when early return is allowed;
//! * with `earlyReturnAllowed`, a sub-step at which the water's load on the body switches on (the body
//!   touches the water) or off (it leaves) ends the step there: `*earlyReturn = true`,
//!   `*lastSuccessfulTime` that sub-step's time, where the next step starts.

use super::super::guard::InstanceHandle;
use super::{guarded_handle, out_pointer};
use crate::fmi3_state_machine::Fmi3Function;
use crate::fmi3_types::{
    fmi3Boolean, fmi3Float64, fmi3Instance, fmi3InstanceEnvironment, Fmi3Status,
    IntermediateUpdateFn, FMI3_FALSE, FMI3_TRUE,
};
use crate::fmu_error::FmuError;
use crate::instance::{ContactWatcher, Fmi3Step};

/// Calls the importer's `intermediateUpdate` at `time`; true if it asks for an early return.
fn intermediate_update(
    callback: IntermediateUpdateFn,
    environment: usize,
    time: f64,
    can_return_early: bool,
) -> bool {
    let mut requested: fmi3Boolean = FMI3_FALSE;
    let mut requested_time: fmi3Float64 = time;
    // SAFETY: `callback` is the importer's non-NULL fmi3IntermediateUpdateCallback, valid while the
    // instance lives; `environment` is the instanceEnvironment it gave, handed back unchanged; both
    // out-pointers point to locals alive across the call. No borrow of the instance is held (the
    // importer may call fmi3GetFloat64 on it from inside the callback).
    unsafe {
        callback(
            environment as fmi3InstanceEnvironment,
            time,
            FMI3_FALSE,
            FMI3_TRUE,
            FMI3_TRUE,
            u8::from(can_return_early),
            &mut requested,
            &mut requested_time,
        );
    }
    requested != FMI3_FALSE
}

/// Advances from `currentCommunicationPoint` (where the last step ended, or where an early return left
/// the instance) by `communicationStepSize` (> 0), sub-stepping internally. It lands on the end unless it
/// returns early (see the module's description). This FMU has no events and never asks to terminate:
/// `*eventHandlingNeeded` and `*terminateSimulation` are false.
///
/// # Safety
/// `instance` must be NULL or a live instance; the four out-pointers must be NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    current_communication_point: fmi3Float64,
    communication_step_size: fmi3Float64,
    no_set_fmu_state_prior_to_current_point: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> Fmi3Status {
    let _ = no_set_fmu_state_prior_to_current_point;
    guarded_handle(instance, Fmi3Function::DoStep, |handle| {
        // SAFETY: NULL or writable by the caller's contract.
        let (event, terminate, early, last) = unsafe {
            (
                out_pointer(event_handling_needed, "eventHandlingNeeded")?,
                out_pointer(terminate_simulation, "terminateSimulation")?,
                out_pointer(early_return, "earlyReturn")?,
                out_pointer(last_successful_time, "lastSuccessfulTime")?,
            )
        };
        let (t, h) = (current_communication_point, communication_step_size);
        let (step, options) = handle.with(|i| {
            let options = i.fmi3.ok_or_else(|| {
                FmuError::new("this instance was made by fmi2Instantiate: step it with fmi2DoStep")
            })?;
            i.begin_fmi3_step(t, h).map(|step| (step, options))
        })?;
        let outcome = run_substeps(handle, step, options);
        let outcome = handle.with(|i| i.end_fmi3_step(outcome.0, outcome.1))?;
        *event = FMI3_FALSE;
        *terminate = FMI3_FALSE;
        *early = u8::from(outcome.early_return);
        *last = outcome.last_successful_time;
        Ok(outcome.status)
    })
}

/// The sub-steps of a step, with the intermediate updates and the early return.
fn run_substeps(
    handle: InstanceHandle,
    mut step: Fmi3Step,
    options: crate::instance::Fmi3Options,
) -> (
    Fmi3Step,
    Result<plunge_core::AdvanceReport, plunge_core::SimulationError>,
) {
    let mut watcher = ContactWatcher::new(&step.simulation);
    let (t, start_time) = (step.t, step.start_time);
    let result = step
        .simulation
        .advance_to_observed(step.target, |simulation| {
            let contact_changed = watcher.after_substep(simulation);
            let mut stop = options.early_return_allowed && contact_changed;
            if let Some(callback) = options.intermediate_update {
                let time = Fmi3Step::master_time(start_time, simulation);
                handle.with(|i| i.enter_intermediate_update(simulation, watcher.progress, t));
                let requested = intermediate_update(
                    callback,
                    options.environment,
                    time,
                    options.early_return_allowed,
                );
                handle.with(|i| i.leave_intermediate_update());
                stop |= options.early_return_allowed && requested;
            }
            stop
        });
    (step, result)
}
