//! A simulation: the scene, its particles and body, and the projection step that advances them.

use crate::error::SimulationError;
use crate::kernel::KernelPair;
use crate::particles::Particles;
use crate::rigid_body::{PrescribedKinematics, RigidBody};
use crate::scene::{BodyMotion, Scene};
use crate::solver::neighbour_search::{build_neighbour_lists, CellGrid, NeighbourLists};
use crate::step::body::{check_inside, place_body_particles};
use crate::step::energy_budget::EnergyBudget;
use crate::step::pressure::PreviousStep;
use crate::step::PassTimings;
use crate::worker_pool::WorkerPool;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

pub use crate::step::pressure::body_load::BodyLoad;

mod advance;
mod initial_layout;
mod step_sequence;
mod time_step_limit;

pub use time_step_limit::{StepLimit, StepLimitCounts};

/// Everything that evolves: saving it and restoring it reproduces a run bit for bit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimulationState {
    pub time: f64,
    pub steps: u64,
    pub particles: Particles,
    pub body: Option<RigidBody>,
    /// Pressure response to a unit body acceleration along x and y (per particle), the warm start of the
    /// next step's response solves; empty unless the body is free.
    pub response_x: Vec<f64>,
    pub response_y: Vec<f64>,
    /// Largest fluid acceleration of the last step (for the time-step limit).
    pub max_acceleration: f64,
    /// Load on the body after the last step.
    pub body_load: BodyLoad,
    /// Free-surface flags of the last step, per fluid particle.
    pub free_surface: Vec<bool>,
    /// ∇p of each fluid particle at the last step (for the free-surface pressure and the Laplacian's
    /// consistency correction of the next).
    pub pressure_gradient: Vec<Vector2<f64>>,
    /// Δt of the last step.
    pub last_dt: f64,
    /// Pressure-solver iterations of the last step (all solves of the step).
    pub last_ppe_iterations: u64,
    /// Sum of pressure-solver iterations over all steps.
    pub ppe_iterations_total: u64,
    /// Fluid particles put back inside after crossing a wall line (a safety net; 0 in a healthy run).
    pub particles_reflected: u64,
    /// Work on the fluid by pass since t = 0 (all zero unless `probes.energy_budget`).
    #[serde(default)]
    pub energy_budget: EnergyBudget,
    /// Fluid particles separated from the body in the last step, which `numerics.separation_memory`
    /// starts the next step from; empty without that option.
    #[serde(default)]
    pub separated: Vec<bool>,
}

impl SimulationState {
    /// What the pressure pass reads of this state, the start of a step.
    fn previous_step(&self) -> PreviousStep<'_> {
        PreviousStep {
            normals: &self.particles.normal,
            layers: &self.particles.layer,
            pressure: &self.particles.pressure,
            gradient: &self.pressure_gradient,
            body: self.body.as_ref(),
            body_start: self.particles.body_start,
            responses: [&self.response_x, &self.response_y],
            steps: self.steps,
            last_iterations: self.last_ppe_iterations,
            separated: &self.separated,
        }
    }
}

/// What one `advance_to` did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AdvanceReport {
    pub substeps: usize,
    pub ppe_iterations: u64,
    /// ∫ F dt of the fluid's force on the body over the advance (Σ F Δt over the sub-steps, with F the
    /// force of each sub-step), N·s/m; zero without a body.
    pub impulse: Vector2<f64>,
}

/// A running simulation. Each instance owns its thread pool; there is no global state.
pub struct Simulation {
    scene: Scene,
    kernels: KernelPair,
    h: f64,
    dx: f64,
    /// Height of the highest fluid at t = 0, for the gravity-wave speed in the time-step limit.
    initial_fluid_height: f64,
    /// Σⱼ Wᵢⱼ over the initial square lattice, 1/m² (see [`crate::kernel::SmoothingKernel::lattice_sum`]):
    /// the summation density is ρ₀ Σⱼ Wᵢⱼ / this, exactly ρ₀ inside the lattice at t = 0.
    lattice_sum: f64,
    /// [`crate::kernel::SmoothingKernel::half_lattice_factors`] of the spacing, with
    /// `numerics.density_near_body = "disc_integral"` (empty otherwise).
    half_lattice_factors: Vec<f64>,
    state: SimulationState,
    pool: WorkerPool,
    /// Estimate the added mass of a prescribed body at the last sub-step of each `advance_to`.
    added_mass_estimation: bool,
    /// Set during the sub-step that should estimate it.
    estimate_added_mass_now: bool,
    /// Wall time per pass (a measurement beside the state, never part of it).
    timings: PassTimings,
    /// Steps taken under each time-step limit (a measurement too).
    step_limits: StepLimitCounts,
}

impl Simulation {
    pub fn scene(&self) -> &Scene {
        &self.scene
    }
    pub fn state(&self) -> &SimulationState {
        &self.state
    }
    pub fn time(&self) -> f64 {
        self.state.time
    }
    pub fn particles(&self) -> &Particles {
        &self.state.particles
    }
    pub fn body(&self) -> Option<&RigidBody> {
        self.state.body.as_ref()
    }
    pub fn smoothing_length(&self) -> f64 {
        self.h
    }
    /// Number of threads of this instance's pool.
    pub fn threads(&self) -> usize {
        self.pool.threads()
    }

    /// Replaces the evolving state (a rollback). The state must come from a simulation of the same scene.
    pub fn set_state(&mut self, state: SimulationState) -> Result<(), SimulationError> {
        let same_layout = state.particles.len() == self.state.particles.len()
            && state.particles.fluid_count == self.state.particles.fluid_count
            && state.particles.body_start == self.state.particles.body_start
            && state.body.is_some() == self.state.body.is_some()
            && state.free_surface.len() == state.particles.fluid_count
            && [&state.response_x, &state.response_y]
                .iter()
                .all(|r| r.is_empty() || r.len() == state.particles.len())
            && state.particles.velocity.len() == state.particles.len()
            && state.particles.pressure.len() == state.particles.len()
            && state.particles.kind.len() == state.particles.len()
            && state.particles.layer.len() == state.particles.len()
            && state.particles.normal.len() == state.particles.len()
            && state.particles.wall_side.len() == state.particles.len()
            && state
                .body
                .as_ref()
                .is_none_or(|b| b.offsets.len() == state.particles.body_count());
        if !same_layout {
            return Err(SimulationError::BadState(
                "the state belongs to a different scene or resolution".into(),
            ));
        }
        self.state = state;
        Ok(())
    }

    /// The state as bytes (bincode), for `fmi2SerializeFMUstate` and checkpoints.
    pub fn serialize_state(&self) -> Vec<u8> {
        bincode::serialize(&self.state).expect("the state always serialises")
    }

    /// Restores bytes from [`Self::serialize_state`] of a simulation of the same scene.
    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<(), SimulationError> {
        let state: SimulationState = bincode::deserialize(bytes)
            .map_err(|e| SimulationError::BadState(format!("corrupt state: {e}")))?;
        self.set_state(state)
    }

    /// Sets the body's trajectory from now on: x(t) = x + v s + ½ a s², s = t − now. Only for a
    /// `prescribed` body. Refuses non-finite values and positions that put the cylinder outside the basin.
    pub fn set_prescribed_kinematics(
        &mut self,
        position: Vector2<f64>,
        velocity: Vector2<f64>,
        acceleration: Vector2<f64>,
    ) -> Result<(), SimulationError> {
        let width = self.scene.basin.width;
        let time = self.state.time;
        let body =
            self.state.body.as_mut().ok_or_else(|| {
                SimulationError::InvalidInput("the scene has no body to move".into())
            })?;
        if body.motion != BodyMotion::Prescribed {
            return Err(SimulationError::InvalidInput(
                "the body's motion is not `prescribed`".into(),
            ));
        }
        let all = [position, velocity, acceleration];
        if all.iter().any(|v| !v.x.is_finite() || !v.y.is_finite()) {
            return Err(SimulationError::InvalidInput(format!(
                "non-finite kinematics: position {position:?}, velocity {velocity:?}, acceleration {acceleration:?}"
            )));
        }
        check_inside(position, body.radius, width, time)?;
        body.kinematics = Some(PrescribedKinematics {
            t0: time,
            position,
            velocity,
            acceleration,
        });
        body.center = position;
        body.velocity = velocity;
        body.acceleration = acceleration;
        place_body_particles(body, &mut self.state.particles);
        Ok(())
    }

    /// A scene's forced oscillation (`body.oscillation_*`) sets the body's kinematics at the start of
    /// each step, as an FMU master sets its inputs at each communication point.
    fn follow_forced_oscillation(&mut self) -> Result<(), SimulationError> {
        let kinematics = self
            .scene
            .body
            .as_ref()
            .and_then(|b| b.oscillation_at(self.state.time));
        match kinematics {
            Some([x, v, a]) => {
                self.set_prescribed_kinematics(Vector2::from(x), Vector2::from(v), Vector2::from(a))
            }
            None => Ok(()),
        }
    }

    /// Wall time spent in each pass since the simulation was made (or the timings cleared).
    pub fn pass_timings(&self) -> &PassTimings {
        &self.timings
    }

    /// How many steps each time-step limit set since the simulation was made (or the counts cleared).
    pub fn step_limit_counts(&self) -> &StepLimitCounts {
        &self.step_limits
    }

    /// Forgets the step-limit counts.
    pub fn clear_step_limit_counts(&mut self) {
        self.step_limits.clear();
    }

    /// Forgets the pass timings measured so far.
    pub fn clear_pass_timings(&mut self) {
        self.timings.clear();
    }

    /// For a prescribed body: estimate the added-mass matrix (the pressure response to unit accelerations)
    /// at the last sub-step of every `advance_to`, at the cost of two more pressure solves there. A free
    /// body always has it.
    pub fn set_added_mass_estimation(&mut self, on: bool) {
        self.added_mass_estimation = on;
    }

    /// Runs `f` in this simulation's thread pool.
    pub fn in_pool<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        self.pool.install(f)
    }

    /// Neighbour lists of the current positions (for diagnostics and tests).
    pub fn neighbour_lists(&self) -> NeighbourLists {
        let p = &self.state.particles;
        let grid = CellGrid::build(&p.position, self.kernels.search_radius());
        self.pool.install(|| {
            build_neighbour_lists(
                &grid,
                &p.position,
                0..p.fluid_count,
                |_| true,
                &self.kernels,
            )
        })
    }

    /// The kernels in use.
    pub fn kernels(&self) -> &KernelPair {
        &self.kernels
    }
}
