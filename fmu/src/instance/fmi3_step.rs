//! What an FMI 3 instance adds to an instance: its options from `fmi3InstantiateCoSimulation`, and
//! `fmi3DoStep` in three parts around the sub-steps, so that the export can call the importer's
//! `intermediateUpdate` between them with the instance let go (the importer reads outputs then):
//!
//! 1. [`Instance::begin_fmi3_step`]: the checks and inputs of a step (FMI 2's), then the simulation taken
//!    out of the instance for the duration of the step ([`Fmi3Step`]);
//! 2. between sub-steps, [`Instance::enter_intermediate_update`] publishes that sub-step's outputs and
//!    enters *Intermediate Update Mode*, [`Instance::leave_intermediate_update`] leaves it;
//! 3. [`Instance::end_fmi3_step`]: the simulation put back, the outputs and the clock of the step, which
//!    ended either at its end or early at a sub-step (early return).
//!
//! The contact that triggers an early return is the water's pressure load on the body switching on
//! (entry) or off (exit): [`ContactWatcher`].

use super::{Instance, Running};
use crate::fmi2_types::Status;
use crate::fmi3_types::IntermediateUpdateCallback;
use crate::fmu_error::FmuError;
use crate::logger::Logger;
use crate::state_machine::MachineState;
use crate::value_store::ValueStore;
use nalgebra::Vector2;
use plunge_core::{AdvanceReport, Simulation, SimulationError};
use std::path::PathBuf;

/// What the importer asked for at `fmi3InstantiateCoSimulation`.
#[derive(Clone, Copy, Debug)]
pub struct Fmi3Options {
    /// `earlyReturnAllowed` (with `eventModeUsed = false`, the only mode this FMU accepts).
    pub early_return_allowed: bool,
    /// `intermediateUpdate`, called after every sub-step when given.
    pub intermediate_update: IntermediateUpdateCallback,
    /// `instanceEnvironment`, kept as an address: handed back to the importer's callbacks, never
    /// dereferenced here.
    pub environment: usize,
}

/// A step under way: the simulation, out of the instance until the step ends.
pub struct Fmi3Step {
    pub simulation: Simulation,
    /// Where the step starts (master time) and how long it is asked to be.
    pub t: f64,
    pub h: f64,
    /// The solver time it ends at unless it returns early.
    pub target: f64,
    /// Master time of the solver's t = 0.
    pub start_time: f64,
    /// The status so far (`Warning` after a position jump).
    status: Status,
    /// The values before the step, restored if it fails (intermediate updates publish outputs).
    store_before: ValueStore,
}

impl Fmi3Step {
    /// The master time the simulation has reached.
    pub fn master_time(start_time: f64, simulation: &Simulation) -> f64 {
        start_time + simulation.time()
    }
}

/// How a step ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fmi3StepOutcome {
    pub status: Status,
    pub early_return: bool,
    /// The master time the instance is at now: the end of the step, or the sub-step it returned at.
    pub last_successful_time: f64,
}

/// Follows the body's contact with the water over the sub-steps of a step, and what they did so far.
///
/// The body is *wet* when the pressure part of the fluid's load on it is not zero. The solver leaves a
/// ring particle out of the load while no fluid particle lies within 1.5 dx of its surface point
/// (`numerics.dry_body_atmosphere`, the default), so the pressure load is exactly zero until the water
/// comes within that distance of the surface, and again once it has all left. (The viscous part is not
/// used: it reaches as far as the kernel, about 2 dx, and is non-zero, if tiny, before the water touches.)
#[derive(Clone, Copy, Debug)]
pub struct ContactWatcher {
    /// `None` before the simulation's first sub-step (no load has been computed yet).
    wet: Option<bool>,
    /// The sub-steps so far, as `advance_to` reports them.
    pub progress: AdvanceReport,
}

impl ContactWatcher {
    pub fn new(simulation: &Simulation) -> ContactWatcher {
        let wet = (simulation.state().steps > 0).then(|| is_wet(simulation));
        ContactWatcher {
            wet,
            progress: AdvanceReport::default(),
        }
    }

    /// Accounts the sub-step just taken; true if it changed the contact (the body entered or left).
    pub fn after_substep(&mut self, simulation: &Simulation) -> bool {
        let state = simulation.state();
        self.progress.substeps += 1;
        self.progress.ppe_iterations += state.last_ppe_iterations;
        self.progress.impulse += state.body_load.total() * state.last_dt;
        let wet = is_wet(simulation);
        let changed = self.wet.is_some_and(|before| before != wet);
        self.wet = Some(wet);
        changed
    }
}

fn is_wet(simulation: &Simulation) -> bool {
    simulation.state().body_load.pressure != Vector2::zeros()
}

impl Instance {
    /// A new FMI 3 instance. `resource_path` is FMI 3's `resourcePath`, a folder path (not a URI).
    pub fn new_fmi3(logger: Logger, resource_path: Option<&str>, options: Fmi3Options) -> Instance {
        let resources = match resource_path {
            Some(path) if !path.is_empty() => Ok(PathBuf::from(path)),
            _ => Err("fmi3InstantiateCoSimulation was given no resourcePath".to_string()),
        };
        let mut instance = Self::with_logger(logger, resources);
        instance.fmi3 = Some(options);
        instance
    }

    /// `fmi3EnterInitializationMode`: FMI 2's `fmi2SetupExperiment` and `fmi2EnterInitializationMode`.
    pub fn enter_fmi3_initialization_mode(
        &mut self,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), FmuError> {
        self.setup_experiment(start_time, stop_time)?;
        self.enter_initialization_mode();
        Ok(())
    }

    /// The first part of `fmi3DoStep`: the checks and inputs, then the simulation taken out.
    pub fn begin_fmi3_step(&mut self, t: f64, h: f64) -> Result<Fmi3Step, FmuError> {
        let store_before = self.store.clone();
        let (status, target) = self.prepare_step(t, h)?;
        let running = self.running.take().expect("step mode implies a simulation");
        Ok(Fmi3Step {
            simulation: running.simulation,
            t,
            h,
            target,
            start_time: self.clock.start_time,
            status,
            store_before,
        })
    }

    /// Publishes the outputs of the sub-step `simulation` has reached (the force mean over the step so
    /// far) and enters Intermediate Update Mode.
    pub fn enter_intermediate_update(
        &mut self,
        simulation: &Simulation,
        progress: AdvanceReport,
        t: f64,
    ) {
        let observables = simulation.observables();
        let time = Fmi3Step::master_time(self.clock.start_time, simulation);
        self.publish_outputs(&observables, progress, Some((Vector2::zeros(), time - t)));
        self.intermediate_time = Some(time);
        self.state = MachineState::StepInProgress;
    }

    /// Back to Step Mode after the importer's `intermediateUpdate` returned.
    pub fn leave_intermediate_update(&mut self) {
        self.intermediate_time = None;
        self.state = MachineState::StepComplete;
    }

    /// FMI 3's `time`: the sub-step's inside an intermediate update, else where the last step ended.
    pub fn fmi3_time(&self) -> f64 {
        self.intermediate_time.unwrap_or(self.clock.time)
    }

    /// The last part of `fmi3DoStep`: the simulation back in place; on success the outputs and the
    /// clock of the step, which ended early if the simulation stopped short of the step's end.
    pub fn end_fmi3_step(
        &mut self,
        step: Fmi3Step,
        result: Result<AdvanceReport, SimulationError>,
    ) -> Result<Fmi3StepOutcome, FmuError> {
        let Fmi3Step {
            simulation,
            t,
            h,
            target,
            start_time,
            status,
            store_before,
        } = step;
        let reached = simulation.time();
        self.running = Some(Running { simulation });
        self.intermediate_time = None;
        let report = match result {
            Ok(report) => report,
            Err(e) => {
                self.store = store_before;
                return Err(e.into());
            }
        };
        // advance_to's own tolerance for having reached its target.
        let early = reached < target - 1e-12 * target.abs().max(1.0);
        let early_end = early.then_some(start_time + reached);
        self.finish_step(t, h, report, early_end);
        if let Some(end) = early_end {
            self.logger.event(&format!(
                "fmi3DoStep from t = {t} s by h = {h} s returned early at t = {end} s"
            ));
        }
        Ok(Fmi3StepOutcome {
            status,
            early_return: early,
            last_successful_time: self.clock.time,
        })
    }

    /// `fmi3GetAdjointDerivative`: the transposed Jacobian of `fmi3GetDirectionalDerivative`.
    pub fn adjoint_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> Result<(), FmuError> {
        let m = self.added_mass_matrix()?;
        crate::directional_derivative::adjoint_derivative(m, unknowns, knowns, seed, sensitivity)
    }
}
