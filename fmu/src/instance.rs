//! An FMU instance: the importer's callbacks and logger, the variables, the simulation and the step logic.
//!
//! Everything here is ordinary safe Rust; the exported functions in `exports` check the arguments and
//! the call sequence and hand over to these methods.

use crate::communication_clock::CommunicationClock;
use crate::fmi2_types::{CallbackFunctions, Status};
use crate::fmu_error::FmuError;
use crate::fmu_state::{SimulationSnapshot, Snapshot, SAVABLE_STATES};
use crate::logger::Logger;
use crate::resource_location::resource_folder;
use crate::scene_builder::{build_scene, publish_effective_values, scene_file};
use crate::state_machine::MachineState;
use crate::value_store::{Value, ValueStore};
use crate::variables::{Causality, Var, Variability};
use nalgebra::Vector2;
use plunge_core::{AdvanceReport, Simulation};
use std::collections::BTreeMap;
use std::ffi::{c_void, CString};
use std::path::PathBuf;

mod fmi3_step;
mod stepping;
pub use fmi3_step::{ContactWatcher, Fmi3Options, Fmi3Step, Fmi3StepOutcome};
pub use stepping::MAX_SUBSTEPS_PER_STEP;

/// The simulation of an initialized instance and the pool its measurements run in.
struct Running {
    simulation: Simulation,
}

/// One FMU instance (`fmi2Component` points to it).
pub struct Instance {
    pub logger: Logger,
    pub state: MachineState,
    /// The resources folder, or why the resource location could not be used (reported when needed).
    resources: Result<PathBuf, String>,
    store: ValueStore,
    clock: CommunicationClock,
    running: Option<Running>,
    /// Saved states, by handle. Handles are `tag | counter`, never dereferenced.
    snapshots: BTreeMap<usize, Snapshot>,
    snapshot_tag: usize,
    snapshot_counter: usize,
    /// Serialized bytes of a snapshot, kept between `fmi2SerializedFMUstateSize` and
    /// `fmi2SerializeFMUstate` so the state is encoded once.
    serialized: Option<(usize, Vec<u8>)>,
    /// The string last returned by `fmi2GetString` stays valid until the next call.
    pub string_results: Vec<CString>,
    /// What an FMI 3 importer asked for at instantiation (`None` for an FMI 2 instance).
    pub fmi3: Option<Fmi3Options>,
    /// Inside an FMI 3 intermediate update: the master time of its sub-step.
    intermediate_time: Option<f64>,
}

impl Instance {
    /// A new instance in the `instantiated` state. `resource_location` is the URI given to
    /// `fmi2Instantiate`; a missing or unusable one is reported only if a resource is needed.
    pub fn new(
        instance_name: &str,
        resource_location: Option<&str>,
        callbacks: CallbackFunctions,
        logging_on: bool,
    ) -> Instance {
        let logger = Logger::new(callbacks, instance_name, logging_on);
        let resources = match resource_location {
            Some(uri) => resource_folder(uri),
            None => Err("fmi2Instantiate was given no resource location".to_string()),
        };
        Self::with_logger(logger, resources)
    }

    /// A new instance in the `instantiated` state with this logger and resources folder.
    fn with_logger(logger: Logger, resources: Result<PathBuf, String>) -> Instance {
        Instance {
            logger,
            state: MachineState::Instantiated,
            resources,
            store: ValueStore::new(),
            clock: CommunicationClock::default(),
            running: None,
            snapshots: BTreeMap::new(),
            snapshot_tag: 0,
            snapshot_counter: 0,
            serialized: None,
            string_results: Vec::new(),
            fmi3: None,
            intermediate_time: None,
        }
    }

    /// Sets the tag that makes this instance's state handles differ from another's.
    pub fn set_snapshot_tag(&mut self, tag: usize) {
        self.snapshot_tag = tag;
    }

    // ----- variables -------------------------------------------------------------------------------

    fn settable(&self, var: Var) -> Result<(), FmuError> {
        let spec = var.spec();
        match spec.causality {
            Causality::Output => Err(FmuError::new(format!(
                "`{}` is an output and cannot be set",
                spec.name
            ))),
            Causality::Parameter
                if spec.variability == Variability::Fixed
                    && !matches!(
                        self.state,
                        MachineState::Instantiated | MachineState::InitializationMode
                    ) =>
            {
                Err(FmuError::new(format!(
                    "`{}` is a fixed parameter: set it before fmi2ExitInitializationMode",
                    spec.name
                )))
            }
            _ => Ok(()),
        }
    }

    fn variable(vr: u32, element: &str) -> Result<Var, FmuError> {
        let var = Var::from_value_reference(vr)
            .ok_or_else(|| FmuError::new(format!("no variable has value reference {vr}")))?;
        if var.spec().kind.element() != element {
            return Err(FmuError::new(format!(
                "value reference {vr} is `{}`, a {} variable, not {element}",
                var.spec().name,
                var.spec().kind.element()
            )));
        }
        Ok(var)
    }

    pub fn set_real(&mut self, vr: u32, value: f64) -> Result<(), FmuError> {
        let var = Self::variable(vr, "Real")?;
        self.settable(var)?;
        if !value.is_finite() {
            return Err(FmuError::new(format!(
                "`{}` = {value} refused: values must be finite numbers",
                var.spec().name
            )));
        }
        self.store.set_by_master(var, Value::Real(value));
        Ok(())
    }

    pub fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), FmuError> {
        let var = Self::variable(vr, "Integer")?;
        self.settable(var)?;
        if var == Var::NumericsThreads && value < 0 {
            return Err(FmuError::new(format!(
                "`numerics.threads` = {value} refused: 0 or more"
            )));
        }
        self.store.set_by_master(var, Value::Integer(value));
        Ok(())
    }

    pub fn set_string(&mut self, vr: u32, value: &str) -> Result<(), FmuError> {
        let var = Self::variable(vr, "String")?;
        self.settable(var)?;
        let text = CString::new(value).expect("came from a C string");
        self.store.set_by_master(var, Value::String(text));
        Ok(())
    }

    pub fn get_real(&self, vr: u32) -> Result<f64, FmuError> {
        Ok(self.store.real(Self::variable(vr, "Real")?))
    }

    /// `fmi2GetDirectionalDerivative`: the force outputs' response to the body's acceleration, from the
    /// added-mass matrix the solver measured at the end of the last step (zero before the first step:
    /// see `directional_derivative`).
    pub fn directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Result<(), FmuError> {
        let m = self.added_mass_matrix()?;
        crate::directional_derivative::directional_derivative(
            m, unknowns, knowns, dv_known, dv_unknown,
        )
    }

    /// The added-mass matrix the directional derivatives come from.
    fn added_mass_matrix(&self) -> Result<[[f64; 2]; 2], FmuError> {
        let exit = if self.fmi3.is_some() {
            "fmi3ExitInitializationMode"
        } else {
            "fmi2ExitInitializationMode"
        };
        let running = self.running.as_ref().ok_or_else(|| {
            FmuError::unsupported(format!(
                "the directional derivatives exist once the fluid is laid out: after {exit}"
            ))
        })?;
        Ok(running
            .simulation
            .body()
            .map_or([[0.0; 2]; 2], |b| b.added_mass))
    }

    pub fn get_integer(&self, vr: u32) -> Result<i32, FmuError> {
        Ok(self.store.integer(Self::variable(vr, "Integer")?))
    }

    pub fn get_string(&self, vr: u32) -> Result<CString, FmuError> {
        Ok(self.store.string(Self::variable(vr, "String")?).clone())
    }

    /// The strings of `refs` kept in the instance (the pointers given out stay valid until the next
    /// string getter call) and their pointers written to `out`, one per reference.
    pub fn get_strings_into(
        &mut self,
        refs: &[u32],
        out: &mut [*const std::ffi::c_char],
    ) -> Result<(), FmuError> {
        let strings = refs
            .iter()
            .map(|r| self.get_string(*r))
            .collect::<Result<Vec<_>, _>>()?;
        self.string_results = strings;
        for (s, o) in self.string_results.iter().zip(out.iter_mut()) {
            *o = s.as_ptr();
        }
        Ok(())
    }

    // ----- life cycle ------------------------------------------------------------------------------

    pub fn setup_experiment(
        &mut self,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), FmuError> {
        if !start_time.is_finite() {
            return Err(FmuError::new(format!(
                "startTime = {start_time} is not finite"
            )));
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return Err(FmuError::new(format!(
                    "stopTime = {stop} is before startTime = {start_time}"
                )));
            }
        }
        self.clock = CommunicationClock::starting_at(start_time, stop_time);
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) {
        self.state = MachineState::InitializationMode;
    }

    /// Builds the scene and lays out the fluid around the body where the inputs put it.
    pub fn exit_initialization_mode(&mut self) -> Result<(), FmuError> {
        let resources = self.resources.as_ref().ok().cloned();
        if self.store.string(Var::ScenePath).is_empty() {
            if let Err(why) = &self.resources {
                return Err(FmuError::new(format!(
                    "cannot find the default scene: {why}"
                )));
            }
        }
        let scene = build_scene(&self.store, resources.as_deref())?;
        let source = scene_file(&self.store, resources.as_deref())?;
        let acceleration = self.input_acceleration();
        let mut simulation = Simulation::new(scene.clone())?;
        let body = scene.body.as_ref().expect("the FMU's scenes have a body");
        simulation.set_prescribed_kinematics(
            Vector2::new(body.center[0], body.center[1]),
            Vector2::new(body.velocity[0], body.velocity[1]),
            acceleration,
        )?;
        // The added_mass output: the pressure response to a unit acceleration at each step's end.
        simulation.set_added_mass_estimation(true);
        publish_effective_values(&mut self.store, &scene);
        let particles = simulation.particles();
        let used_dx = simulation.scene().numerics.dx;
        let fitted = if used_dx == scene.numerics.dx {
            String::new()
        } else {
            format!(
                " (numerics.dx = {} m fitted to a whole number of spacings across the basin)",
                scene.numerics.dx
            )
        };
        self.logger.event(&format!(
            "initialized from {}: {} fluid particles, {} in all, dx = {used_dx} m{fitted}, {} threads; cylinder at ({}, {}) m",
            source.display(),
            particles.fluid_count,
            particles.len(),
            simulation.threads(),
            body.center[0],
            body.center[1]
        ));
        let observables = simulation.observables();
        self.running = Some(Running { simulation });
        self.publish_outputs(&observables, AdvanceReport::default(), None);
        self.state = MachineState::StepComplete;
        Ok(())
    }

    pub fn terminate(&mut self) {
        self.state = MachineState::Terminated;
        self.logger.event(&format!(
            "terminated at t = {} s after {} steps",
            self.clock.time, self.clock.steps
        ));
    }

    /// Back to the state after `fmi2Instantiate`: start values, no simulation. Saved states stay valid.
    pub fn reset(&mut self) {
        self.running = None;
        self.store = ValueStore::new();
        self.clock = CommunicationClock::default();
        self.serialized = None;
        self.state = MachineState::Instantiated;
        self.logger.event("reset");
    }

    /// The master time of the last completed step.
    pub fn time(&self) -> f64 {
        self.clock.time
    }

    // ----- saved states ----------------------------------------------------------------------------

    fn snapshot(&self) -> Snapshot {
        Snapshot {
            machine_state: self.state,
            store: self.store.clone(),
            clock: self.clock,
            simulation: self.running.as_ref().map(|r| SimulationSnapshot {
                scene: r.simulation.scene().clone(),
                state: r.simulation.state().clone(),
            }),
        }
    }

    fn register(&mut self, snapshot: Snapshot) -> usize {
        self.snapshot_counter += 1;
        let handle = self.snapshot_tag | self.snapshot_counter;
        self.snapshots.insert(handle, snapshot);
        handle
    }

    /// `fmi2GetFMUstate`: saves into `existing` (a handle of this instance) or a new handle.
    pub fn get_fmu_state(&mut self, existing: usize) -> Result<usize, FmuError> {
        if !SAVABLE_STATES.contains(&self.state) {
            return Err(FmuError::new(format!(
                "the instance is in the `{}` state, which cannot be saved; restore an earlier state or reset",
                self.state
            )));
        }
        let snapshot = self.snapshot();
        if existing == 0 {
            return Ok(self.register(snapshot));
        }
        let slot = self
            .snapshots
            .get_mut(&existing)
            .ok_or_else(|| unknown_handle(existing))?;
        *slot = snapshot;
        if self
            .serialized
            .as_ref()
            .is_some_and(|(h, _)| *h == existing)
        {
            self.serialized = None;
        }
        Ok(existing)
    }

    /// `fmi2SetFMUstate`: restores a saved state (also out of the error state).
    pub fn set_fmu_state(&mut self, handle: usize) -> Result<(), FmuError> {
        let snapshot = self
            .snapshots
            .get(&handle)
            .ok_or_else(|| unknown_handle(handle))?
            .clone();
        self.restore(snapshot)
    }

    fn restore(&mut self, snapshot: Snapshot) -> Result<(), FmuError> {
        match snapshot.simulation {
            None => self.running = None,
            Some(SimulationSnapshot { scene, state }) => {
                let reuse = self
                    .running
                    .as_ref()
                    .is_some_and(|r| r.simulation.scene() == &scene);
                if reuse {
                    let running = self.running.as_mut().expect("checked");
                    running.simulation.set_state(state)?;
                } else {
                    let mut simulation = Simulation::new(scene)?;
                    simulation.set_state(state)?;
                    simulation.set_added_mass_estimation(true);
                    self.running = Some(Running { simulation });
                }
            }
        }
        self.store = snapshot.store;
        self.clock = snapshot.clock;
        self.state = snapshot.machine_state;
        Ok(())
    }

    /// `fmi2FreeFMUstate`.
    pub fn free_fmu_state(&mut self, handle: usize) -> Result<(), FmuError> {
        self.snapshots
            .remove(&handle)
            .ok_or_else(|| unknown_handle(handle))?;
        if self.serialized.as_ref().is_some_and(|(h, _)| *h == handle) {
            self.serialized = None;
        }
        Ok(())
    }

    /// The byte form of a saved state (cached until the state changes).
    pub fn serialized_fmu_state(&mut self, handle: usize) -> Result<&[u8], FmuError> {
        let cached = matches!(&self.serialized, Some((h, _)) if *h == handle);
        if !cached {
            let snapshot = self
                .snapshots
                .get(&handle)
                .ok_or_else(|| unknown_handle(handle))?;
            self.serialized = Some((handle, snapshot.to_bytes()));
        }
        Ok(&self.serialized.as_ref().expect("just set").1)
    }

    /// `fmi2DeSerializeFMUstate`: a new handle for the state in `bytes`.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<usize, FmuError> {
        let snapshot = Snapshot::from_bytes(bytes)?;
        if let Some(sim) = &snapshot.simulation {
            // Check now that the state fits its scene, rather than at fmi2SetFMUstate.
            let mut probe = Simulation::new(sim.scene.clone())?;
            let highest = plunge_core::scene::highest_body_centre(
                &probe.scene().basin,
                probe.scene().numerics.dx,
            );
            crate::fmu_state::check_fits_layout(&sim.state, probe.state(), highest)?;
            probe.set_state(sim.state.clone())?;
        }
        Ok(self.register(snapshot))
    }

    /// The handle as the C side sees it.
    pub fn handle_pointer(handle: usize) -> *mut c_void {
        handle as *mut c_void
    }
}

fn unknown_handle(handle: usize) -> FmuError {
    FmuError::new(format!(
        "FMU state {handle:#x} is not a live state of this instance (freed, or made by another instance)"
    ))
}
