//! A simulation: the scene, its particles and body, and the projection step that advances them.

use crate::boundary::{body_ring_offsets, body_sites, in_water, layer_count, layout_basin};
use crate::error::{SceneError, SimulationError};
use crate::kernel::KernelPair;
use crate::particles::{ParticleKind, Particles, WallSide};
use crate::rigid_body::{PrescribedKinematics, RigidBody};
use crate::scene::{BodyMotion, DensityNearBody, Scene};
use crate::solver::neighbour_search::{build_neighbour_lists, CellGrid, NeighbourLists};
use crate::step::body::{check_inside, move_body, place_body_particles};
use crate::step::context::numerical_viscosity;
use crate::step::correction::{correct_velocities, move_particles, Correction};
use crate::step::divergence::velocity_divergence;
use crate::step::energy_budget::{BudgetProbe, EnergyBudget, MovingPass};
use crate::step::free_surface::{detect_free_surface, BodyDisc, SurfaceDetection};
use crate::step::neighbours::{find_neighbours, Neighbours};
use crate::step::prediction::{predict_velocities, repulsion_accelerations, Prediction, Repulsion};
use crate::step::pressure::{solve_pressure, PressureInputs, PressureOutcome, PreviousStep};
use crate::step::safety::apply_safety_net;
use crate::step::shifting::shift_particles;
use crate::step::{Pass, PassTimings, StepContext};
use crate::sync_grid::SyncGrid;
use crate::worker_pool::WorkerPool;
use nalgebra::Vector2;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

pub use crate::step::pressure::body_load::BodyLoad;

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
            separated: &self.separated,
        }
    }

    /// The end of a step of length `dt`: what the next step reads, and the counters.
    fn record_step(
        &mut self,
        dt: f64,
        free_surface: Vec<bool>,
        corrected: Correction,
        iterations: u64,
    ) {
        self.free_surface = free_surface;
        self.pressure_gradient = corrected.gradient;
        self.max_acceleration = corrected.max_acceleration;
        self.time += dt;
        self.steps += 1;
        self.last_dt = dt;
        self.last_ppe_iterations = iterations;
        self.ppe_iterations_total += iterations;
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
}

impl Simulation {
    /// Lays out the scene's particles and body.
    pub fn new(mut scene: Scene) -> Result<Self, SimulationError> {
        scene.validate()?;
        scene.numerics.dx = lattice_spacing(scene.numerics.dx, scene.basin.width);
        let threads = scene.numerics.threads;
        let pool = WorkerPool::new(threads).map_err(|e| SceneError::new("numerics.threads", e))?;
        let dx = scene.numerics.dx;
        let h = scene.numerics.h_over_dx * dx;
        let kernels = KernelPair::new(scene.numerics.kernel, h);
        let layers = layer_count(kernels.search_radius(), dx);
        let body = scene.body.as_ref().map(RigidBody::new);
        let taken = body.as_ref().map_or_else(Default::default, |b| {
            body_sites(b.center, b.radius, dx, &|p| in_water(&scene.basin, p))
        });
        let excluded = |p: Vector2<f64>| {
            let site = ((p.x / dx).floor() as i64, (p.y / dx).floor() as i64);
            taken.contains(&site)
        };
        let mut particles = layout_basin(&scene, layers, &excluded);
        let mut body = body;
        if let Some(b) = body.as_mut() {
            for (offset, layer) in body_ring_offsets(b.radius, dx, layers) {
                let normal = if offset.norm() > 0.0 {
                    offset / offset.norm()
                } else {
                    Vector2::new(0.0, 1.0)
                };
                particles.push(
                    ParticleKind::Body,
                    b.center + offset,
                    layer,
                    normal,
                    WallSide::None,
                );
                b.offsets.push(offset);
            }
            let start = particles.body_start;
            for k in 0..b.offsets.len() {
                particles.velocity[start + k] = b.point_velocity(b.rotated_offset(k));
            }
        }
        if particles.fluid_count == 0 {
            return Err(
                SceneError::new("basin.water_depth", "the scene has no fluid particles").into(),
            );
        }
        let initial_fluid_height = particles.position[..particles.fluid_count]
            .iter()
            .map(|p| p.y)
            .fold(0.0, f64::max)
            + 0.5 * dx;
        let free_body = body.as_ref().is_some_and(|b| b.motion == BodyMotion::Free);
        let lattice_sum = kernels.smoothing.lattice_sum(dx);
        let half_lattice_factors = match scene.numerics.density_near_body {
            DensityNearBody::DiscIntegral => kernels.smoothing.half_lattice_factors(dx),
            DensityNearBody::Rest => Vec::new(),
        };
        let n = particles.len();
        let state = SimulationState {
            time: 0.0,
            steps: 0,
            free_surface: vec![false; particles.fluid_count],
            // Hydrostatic to start with: ∇p = ρ₀ g, pointing down (this said −ρ₀ g up to 118c9e7, which
            // gave the first step no surface pressure and the wrong sign of the Laplacian's correction).
            pressure_gradient: vec![
                Vector2::new(0.0, -scene.fluid.density * scene.fluid.gravity);
                particles.fluid_count
            ],
            particles,
            body,
            response_x: if free_body { vec![0.0; n] } else { Vec::new() },
            response_y: if free_body { vec![0.0; n] } else { Vec::new() },
            max_acceleration: 0.0,
            body_load: BodyLoad::default(),
            last_dt: 0.0,
            last_ppe_iterations: 0,
            ppe_iterations_total: 0,
            particles_reflected: 0,
            energy_budget: EnergyBudget::default(),
            separated: Vec::new(),
        };
        Ok(Self {
            scene,
            kernels,
            h,
            dx,
            initial_fluid_height,
            lattice_sum,
            half_lattice_factors,
            state,
            pool,
            added_mass_estimation: false,
            estimate_added_mass_now: false,
            timings: PassTimings::default(),
        })
    }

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

    /// The Δt the next step would take: Δt ≤ C h / v, Δt ≤ ¼√(h/a), Δt ≤ h²/(8ν), the body moving at most
    /// 0.15 dx, and Δt ≤ `numerics.dt_max`. v is at least the gravity-wave speed √(g H) of the initial water.
    ///
    /// A body out of the fluid's reach (its surface farther than the kernel support plus dx from every
    /// fluid particle) moves ballistically and exactly (x += v Δt + ½ a Δt²), so neither its speed in the
    /// Courant limit nor the 0.15 dx limit applies: it may close half its gap to the fluid in a step. The
    /// reference drop falls 0.32 s through air at up to 3.13 m/s before it touches the water.
    pub fn stable_dt(&self) -> f64 {
        let st = &self.state;
        let nf = st.particles.fluid_count;
        let max_speed = self.pool.install(|| {
            st.particles.velocity[..nf]
                .par_iter()
                .map(|v| v.norm())
                .reduce(|| 0.0, f64::max)
        });
        let body_speed = st.body.as_ref().map_or(0.0, |b| {
            b.velocity.norm() + b.angular_velocity.abs() * b.radius
        });
        // The moving body's clearance beyond the fluid's reach (≤ 0 in contact); a body at rest has no
        // speed limit to relax.
        let clearance = st
            .body
            .as_ref()
            .filter(|_| body_speed > 0.0)
            .map_or(0.0, |b| {
                let nearest = self.pool.install(|| {
                    st.particles.position[..nf]
                        .par_iter()
                        .map(|x| (x - b.center).norm())
                        .reduce(|| f64::INFINITY, f64::min)
                });
                nearest - b.radius - self.kernels.search_radius() - self.dx
            });
        let body_in_reach = clearance <= 0.0;
        let wave_speed = (self.scene.fluid.gravity * self.initial_fluid_height).sqrt();
        let courant_body_speed = if body_in_reach { body_speed } else { 0.0 };
        let v = max_speed.max(courant_body_speed).max(wave_speed).max(1e-6);
        let n = &self.scene.numerics;
        let mut dt = n.cfl * self.h / v;
        if st.max_acceleration > 0.0 {
            dt = dt.min(0.25 * (self.h / st.max_acceleration).sqrt());
        }
        let viscosity = self.scene.fluid.viscosity + self.artificial_viscosity();
        if viscosity > 0.0 {
            dt = dt.min(0.125 * self.h * self.h / viscosity);
        }
        if body_speed > 0.0 {
            dt = dt.min(if body_in_reach {
                0.15 * self.dx / body_speed
            } else {
                // The gap closes at most at the body's speed plus the fastest fluid particle's.
                (0.5 * clearance).max(0.15 * self.dx) / (body_speed + max_speed)
            });
        }
        let stiffness = self.scene.free_surface.repulsion_stiffness;
        if stiffness > 0.0 {
            // The repulsion is an explicit spring of frequency √K: keep √K Δt ≤ 0.5.
            dt = dt.min(0.5 / stiffness.sqrt());
        }
        dt.min(n.dt_max)
    }

    /// The numerical viscosity between fluid particles, ν_a = α h √(g H₀) (`numerics.artificial_viscosity`).
    pub fn artificial_viscosity(&self) -> f64 {
        numerical_viscosity(&self.scene, self.h, self.initial_fluid_height)
    }

    /// Advances to exactly `t_target` in as many sub-steps as the stability limits need. On error the state
    /// is what it was before the call.
    ///
    /// Sub-steps never cross a multiple of `numerics.sync_interval` T: the solver lands on every kT, and
    /// within each stretch takes n equal steps, n = ⌈remaining / Δt_stable⌉. The sequence of sub-steps so
    /// depends on the state alone, not on where the caller asks to stop, as long as those targets are
    /// multiples of T: advancing to 5 ms in one call or in five calls of 1 ms gives bit-identical states.
    /// A target within rounding (1e-9 relative) of a multiple of T is taken as that multiple.
    pub fn advance_to(&mut self, t_target: f64) -> Result<AdvanceReport, SimulationError> {
        if !t_target.is_finite() || t_target < self.state.time {
            return Err(SimulationError::InvalidInput(format!(
                "cannot advance from t = {} s to t = {t_target} s",
                self.state.time
            )));
        }
        let sync = SyncGrid::new(self.scene.numerics.sync_interval);
        let t_target = sync.snap(t_target);
        let backup = self.state.clone();
        let mut report = AdvanceReport::default();
        let eps = 1e-12 * t_target.abs().max(1.0);
        while self.state.time < t_target - eps {
            let stretch_end = sync.next_after(self.state.time).min(t_target);
            let remaining = stretch_end - self.state.time;
            let stable = self.stable_dt();
            // A relative margin, so that a remainder that differs from the stable step by rounding alone
            // is taken in one step rather than two.
            let count = (remaining / (stable * (1.0 + 1e-9))).ceil().max(1.0);
            let lands = count == 1.0;
            let dt = if lands { remaining } else { remaining / count };
            let last = lands && stretch_end == t_target;
            self.estimate_added_mass_now = self.added_mass_estimation && last;
            let result = self.step(dt);
            self.estimate_added_mass_now = false;
            if let Err(e) = result {
                self.state = backup;
                return Err(e);
            }
            if lands {
                self.state.time = stretch_end;
            }
            report.substeps += 1;
            report.ppe_iterations += self.state.last_ppe_iterations;
            report.impulse += self.state.body_load.total() * dt;
        }
        self.state.time = self.state.time.max(t_target);
        Ok(report)
    }

    /// One sub-step of length `dt` outside the sync grid (for a caller that picks its own steps, as
    /// `plunge run` does with [`Self::stable_dt`]). On error the state is what it was before the call.
    pub fn advance_by(&mut self, dt: f64) -> Result<(), SimulationError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(SimulationError::InvalidInput(format!(
                "cannot take a step of {dt} s"
            )));
        }
        let backup = self.state.clone();
        let result = self.step(dt);
        if result.is_err() {
            self.state = backup;
        }
        result
    }

    /// One projection step of length `dt`.
    pub fn step(&mut self, dt: f64) -> Result<(), SimulationError> {
        self.follow_forced_oscillation()?;
        let pool = self.pool.handle();
        pool.install(|| self.step_in_pool(dt))
    }

    /// One step: the passes of [`crate::step`] in order, each timed in [`Self::pass_timings`].
    fn step_in_pool(&mut self, dt: f64) -> Result<(), SimulationError> {
        let ctx = StepContext::new(
            &self.scene,
            &self.kernels,
            self.initial_fluid_height,
            self.lattice_sum,
            dt,
            self.state.time,
        );
        let width = self.scene.basin.width;
        let body_start = self.state.particles.body_start;
        let repulsion = Repulsion::new(&self.scene.free_surface, ctx.dx, body_start);
        let estimate_added_mass = self.estimate_added_mass_now;
        let (timings, st) = (&mut self.timings, &mut self.state);
        let half_lattice_factors = &self.half_lattice_factors[..];
        let p = &st.particles;
        let nf = p.fluid_count;
        let positions = p.position.clone();
        let previous = st.previous_step();
        let mass = ctx.rest_density * ctx.volume;
        let on = self.scene.probes.energy_budget;
        let mut probe = BudgetProbe::new(on, st.energy_budget, mass, ctx.gravity, dt);

        // 1. Neighbours of the start-of-step positions.
        let nl = timings.time(Pass::Neighbours, || {
            find_neighbours(ctx.kernels, &positions, nf)
        });
        // 2. The free surface (∇·r below a threshold) and its given pressure.
        let surface = timings.time(Pass::FreeSurface, || {
            let disc = st.body.as_ref().map(|b| BodyDisc {
                centre: b.center,
                radius: b.radius,
                positions: &positions,
                half_lattice_factors,
            });
            detect_free_surface(&ctx, &nl.fluid, previous.gradient, body_start, disc)
        });
        // 3. Prediction u* = u + Δt (g + ν∇²u + repulsion).
        let prediction = timings.time(Pass::Prediction, || {
            let free = &surface.free_surface;
            predict_velocities(&ctx, &nl.fluid, &p.velocity, free, &repulsion, body_start)
        });
        probe.prediction(&p.velocity[..nf], &prediction.velocity, || {
            repulsion_accelerations(&nl.fluid, &p.velocity, &surface.free_surface, &repulsion)
        });
        // 4. Its divergence, the source of the pressure Poisson equation.
        let divergence = timings.time(Pass::Divergence, || {
            velocity_divergence(&nl.fluid, &prediction.velocity, ctx.volume, nf)
        });
        // 5. Pressure: ∇·(∇p/ρ₀) = ∇·u*/Δt with p given on the surface, ∂p/∂n = ρ₀ (g − a)·n on walls and
        // body, and the body's load (a free body's acceleration from Newton's law with its added mass).
        let inputs = PressureInputs {
            neighbours: &nl,
            surface: &surface,
            divergence: &divergence,
            prediction: &prediction,
            positions: &positions,
            previous,
            basin_width: width,
            estimate_added_mass,
            repulsion_on: repulsion.is_on(),
            measure_pairwise: self.scene.probes.pairwise_force,
        };
        let outcome = solve_pressure(&ctx, &inputs, timings)?;
        // 6–9. Correction, move, body, shifting, safety net.
        let fluid = FluidPasses {
            neighbours: nl,
            surface,
            prediction,
            outcome,
        };
        move_passes(st, timings, &ctx, fluid, probe, width)
    }

    /// Wall time spent in each pass since the simulation was made (or the timings cleared).
    pub fn pass_timings(&self) -> &PassTimings {
        &self.timings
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

/// What passes 1–5 of a step produce for passes 6–9.
struct FluidPasses {
    neighbours: Neighbours,
    surface: SurfaceDetection,
    prediction: Prediction,
    outcome: PressureOutcome,
}

/// Passes 6–9 of a step: the correction u = u* − Δt ∇p/ρ₀ and the move x += Δt u, the body, shifting and
/// the safety net; then the state records the step.
fn move_passes(
    st: &mut SimulationState,
    timings: &mut PassTimings,
    ctx: &StepContext,
    fluid: FluidPasses,
    mut probe: BudgetProbe,
    width: f64,
) -> Result<(), SimulationError> {
    let FluidPasses {
        neighbours: nl,
        surface,
        prediction,
        outcome,
    } = fluid;
    let (nf, dt, numerics) = (st.particles.fluid_count, ctx.dt, ctx.numerics);
    let p = &st.particles;
    // 6. Correction u = u* − Δt ∇p/ρ₀, and the move x += Δt u.
    let corrected = timings.time(Pass::Correction, || {
        let (u_star, u) = (&prediction.velocity, &p.velocity[..nf]);
        correct_velocities(ctx, &nl.fluid, &outcome.pressure, u_star, u)
    });
    probe.correction(&prediction.velocity, &corrected.velocity);
    let particles = &mut st.particles;
    particles.velocity[..nf].copy_from_slice(&corrected.velocity);
    probe.moving(MovingPass::Motion, particles, nf, |p| {
        move_particles(&mut p.position[..nf], &corrected.velocity, dt)
    });
    particles.pressure = outcome.pressure;
    st.separated = outcome.separated;
    // 7. The body moves with its acceleration and carries its particles.
    if let (Some(b), Some(body)) = (st.body.as_mut(), outcome.body) {
        let velocity_before = b.velocity;
        timings.time(Pass::Body, || {
            move_body(b, particles, &body, ctx.time, dt, width)
        })?;
        probe.body_work(body.load.total(), velocity_before, b.velocity);
        if let Some([rx, ry]) = body.responses {
            (st.response_x, st.response_y) = (rx, ry);
        }
        st.body_load = body.load;
    }
    // 8. Shifting, which keeps the particles evenly spread.
    if numerics.shifting && numerics.shifting_coefficient > 0.0 {
        probe.moving(MovingPass::Shifting, particles, nf, |p| {
            let near = &surface.near_surface;
            timings.time(Pass::Shifting, || {
                shift_particles(ctx, &nl.fluid, &mut p.position, &p.velocity, near)
            })
        });
    }
    // 9. The safety net: particles back inside the walls and outside the body.
    let body = st.body.as_ref();
    st.particles_reflected += probe.moving(MovingPass::Safety, particles, nf, |p| {
        let (x, u) = (&mut p.position[..nf], &mut p.velocity[..nf]);
        timings.time(Pass::Safety, || {
            apply_safety_net(body, x, u, width, ctx.dx, ctx.time + dt)
        })
    })?;
    st.energy_budget = probe.budget();
    st.record_step(dt, surface.free_surface, corrected, outcome.iterations);
    Ok(())
}

/// The spacing the lattice uses: `dx` itself when the basin width is a whole number of spacings (to
/// rounding), else width / round(width / dx), the nearest spacing that is. With a spacing that does not
/// divide the width, the last fluid column sat 0.71 dx from the right wall's first boundary column at
/// dx = 3.5 mm in the 1 m basin: the crowded column squirted off the wall, and the still tank moved at
/// 0.1 m/s within 0.15 s (pressure error 6.6e-3 against 1e-5 at 5 mm).
fn lattice_spacing(dx: f64, width: f64) -> f64 {
    let columns = (width / dx).round().max(1.0);
    let fitted = width / columns;
    if ((fitted - dx) / dx).abs() < 1e-9 {
        dx
    } else {
        fitted
    }
}

#[cfg(test)]
mod tests {
    use super::lattice_spacing;

    #[test]
    fn a_spacing_that_divides_the_width_is_kept_bit_for_bit() {
        for dx in [0.01, 0.005, 0.0025, 0.02] {
            assert_eq!(lattice_spacing(dx, 1.0).to_bits(), dx.to_bits());
        }
        assert_eq!(lattice_spacing(0.005, 0.6).to_bits(), 0.005f64.to_bits());
    }

    #[test]
    fn a_spacing_that_does_not_divide_the_width_is_fitted_to_it() {
        for (dx, columns) in [(0.0035, 286.0), (0.0075, 133.0), (0.018, 56.0)] {
            let fitted = lattice_spacing(dx, 1.0);
            assert_eq!(fitted, 1.0 / columns);
            assert!((fitted * columns - 1.0).abs() < 1e-12);
        }
    }
}
