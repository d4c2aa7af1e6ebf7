//! A simulation: the scene, its particles and body, and the projection step that advances them.

use crate::boundary::{body_ring_offsets, layer_count, layout_basin};
use crate::error::{SceneError, SimulationError};
use crate::kernel::KernelPair;
use crate::particles::{ParticleKind, Particles, WallSide};
use crate::rigid_body::{PrescribedKinematics, RigidBody};
use crate::scene::{BodyMotion, Scene};
use crate::solver::bicgstab;
use crate::solver::block_ilu;
use crate::solver::neighbour_search::{build_neighbour_lists, CellGrid, NeighbourLists};
use crate::solver::parallel::ordered_sum;
use crate::solver::preconditioner::Preconditioner;
use crate::solver::pressure_gradient::pressure_gradient;
use crate::solver::pressure_poisson::{assemble, PoissonInputs, NOT_AN_UNKNOWN};
use crate::solver::shifting::{shift_displacements, ShiftParameters};
use crate::sync_grid::SyncGrid;
use crate::worker_pool::WorkerPool;
use nalgebra::{Matrix2, Vector2};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Hydrodynamic load on the body per metre of span: fluid on body, gravity excluded.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BodyLoad {
    /// −∮ p n dΓ, N/m.
    pub pressure: Vector2<f64>,
    /// Viscous part (pairwise viscous forces of the fluid on the body particles), N/m.
    pub viscous: Vector2<f64>,
    /// Torque about the centre, N·m/m, counter-clockwise.
    pub torque: f64,
}

impl BodyLoad {
    pub fn total(&self) -> Vector2<f64> {
        self.pressure + self.viscous
    }
}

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
    volume: f64,
    gravity: Vector2<f64>,
    /// Height of the highest fluid at t = 0, for the gravity-wave speed in the time-step limit.
    initial_fluid_height: f64,
    /// Σⱼ Wᵢⱼ over the initial square lattice, 1/m² (see [`crate::kernel::SmoothingKernel::lattice_sum`]):
    /// the summation density is ρ₀ Σⱼ Wᵢⱼ / this, exactly ρ₀ inside the lattice at t = 0.
    lattice_sum: f64,
    state: SimulationState,
    pool: WorkerPool,
    /// Estimate the added mass of a prescribed body at the last sub-step of each `advance_to`.
    added_mass_estimation: bool,
    /// Set during the sub-step that should estimate it.
    estimate_added_mass_now: bool,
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
        let excluded = |p: Vector2<f64>| {
            body.as_ref()
                .is_some_and(|b| (p - b.center).norm() < b.radius)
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
        let n = particles.len();
        let state = SimulationState {
            time: 0.0,
            steps: 0,
            free_surface: vec![false; particles.fluid_count],
            // Hydrostatic to start with: ∇p = −ρ₀ g.
            pressure_gradient: vec![
                Vector2::new(0.0, scene.fluid.density * scene.fluid.gravity);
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
        };
        Ok(Self {
            gravity: Vector2::new(0.0, -scene.fluid.gravity),
            scene,
            kernels,
            h,
            dx,
            volume: dx * dx,
            initial_fluid_height,
            lattice_sum,
            state,
            pool,
            added_mass_estimation: false,
            estimate_added_mass_now: false,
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
        let start = self.state.particles.body_start;
        for k in 0..body.offsets.len() {
            let offset = body.rotated_offset(k);
            self.state.particles.position[start + k] = body.center + offset;
            self.state.particles.velocity[start + k] = body.point_velocity(offset);
        }
        Ok(())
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
        self.scene.numerics.artificial_viscosity
            * self.h
            * (self.scene.fluid.gravity * self.initial_fluid_height).sqrt()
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
        let pool = self.pool.handle();
        pool.install(|| self.step_in_pool(dt))
    }

    fn step_in_pool(&mut self, dt: f64) -> Result<(), SimulationError> {
        let rho0 = self.scene.fluid.density;
        let nu = self.scene.fluid.viscosity;
        let nu_fluid = nu + self.artificial_viscosity();
        let volume = self.volume;
        let g = self.gravity;
        let h = self.h;
        let eta_sq = 0.01 * h * h;
        let numerics = self.scene.numerics.clone();
        let kernels = &self.kernels;
        let st = &mut self.state;
        let nf = st.particles.fluid_count;
        let n = st.particles.len();
        let time = st.time;

        // 1. Neighbours.
        let positions = st.particles.position.clone();
        let grid = CellGrid::build(&positions, kernels.search_radius());
        let fluid_nl = build_neighbour_lists(&grid, &positions, 0..nf, |_| true, kernels);
        let boundary_nl = build_neighbour_lists(&grid, &positions, nf..n, |j| j < nf, kernels);

        // 2. Density, divergence of position, free surface.
        let w0 = kernels.smoothing.value(0.0);
        let lattice_sum = self.lattice_sum;
        let threshold = numerics.free_surface_threshold;
        let near_threshold = threshold + 0.3;
        let (density, divergence_r): (Vec<f64>, Vec<f64>) = (0..nf)
            .into_par_iter()
            .map(|i| {
                let mut sum_w = w0;
                let mut div_r = 0.0;
                for nb in fluid_nl.of(i) {
                    sum_w += nb.w;
                    div_r -= volume * nb.r_ij.norm_squared() * nb.dw;
                }
                // The density-invariant source corrects volume drift where the support is full; near the
                // free surface the summation density is low because the support is cut, and the source
                // would squeeze the surface layers together, so it is left out there (density taken as ρ₀).
                let rho = if div_r < near_threshold {
                    rho0
                } else {
                    rho0 * sum_w / lattice_sum
                };
                (rho, div_r)
            })
            .unzip();
        let free_surface: Vec<bool> = divergence_r.iter().map(|&d| d < threshold).collect();
        let near_surface: Vec<bool> = divergence_r.iter().map(|&d| d < near_threshold).collect();
        // A free-surface particle lies about dx/2 inside the surface: its pressure is what last step's
        // gradient gives over that distance along the outward normal n = −Σⱼ Vⱼ∇Wᵢⱼ/|…| (zero in a splash).
        let half_dx = 0.5 * self.dx;
        let previous_gradient = &st.pressure_gradient;
        let surface_pressure: Vec<f64> = (0..nf)
            .into_par_iter()
            .map(|i| {
                if !free_surface[i] || !numerics.surface_pressure_offset {
                    return 0.0;
                }
                let mut inward = Vector2::zeros();
                for nb in fluid_nl.of(i) {
                    inward += nb.r_ij * (nb.dw * volume);
                }
                let norm = inward.norm();
                if norm == 0.0 {
                    return 0.0;
                }
                let outward = -inward / norm;
                (-previous_gradient[i].dot(&outward) * half_dx).max(0.0)
            })
            .collect();

        // 3. Prediction: u* = u + Δt (g + ν∇²u + repulsion).
        let velocity = &st.particles.velocity;
        let body_start = st.particles.body_start;
        let viscous_on = nu_fluid > 0.0;
        let repulsion_k = self.scene.free_surface.repulsion_stiffness;
        let repulsion_r0 = self.scene.free_surface.repulsion_range * self.dx;
        let zeta = self.scene.free_surface.repulsion_damping;
        let damping_fluid = zeta * (2.0 * repulsion_k).sqrt();
        let damping_boundary = zeta * 2.0 * repulsion_k.sqrt();
        // Per fluid particle: its acceleration, and the parts of it that body particles cause (viscous,
        // contact), whose reactions load the body.
        let parts: Vec<(Vector2<f64>, Vector2<f64>, Vector2<f64>)> = (0..nf)
            .into_par_iter()
            .map(|i| {
                let mut a = g;
                let mut viscous_body = Vector2::zeros();
                let mut contact_body = Vector2::zeros();
                if viscous_on || repulsion_k > 0.0 {
                    for nb in fluid_nl.of(i) {
                        let j = nb.j as usize;
                        if viscous_on {
                            let r_sq = nb.r_ij.norm_squared();
                            // Morris, Fox & Zhu (1997): 2ν Vⱼ rᵢⱼ·∇Wᵢⱼ/(rᵢⱼ² + η²) (uᵢ − uⱼ), with
                            // the numerical ν_a added between fluid particles only.
                            let pair_nu = if j < nf { nu_fluid } else { nu };
                            let f = 2.0 * pair_nu * volume * r_sq * nb.dw / (r_sq + eta_sq);
                            let term = (velocity[i] - velocity[j]) * f;
                            a += term;
                            if j >= body_start {
                                viscous_body += term;
                            }
                        }
                        // The repulsion ½K(r₀ − r)² acts where a free-surface particle is involved; against a
                        // boundary particle it keeps splashes and sheets (whose pressure is given, not solved)
                        // from passing through walls and the body.
                        let surface_pair = free_surface[i] || (j < nf && free_surface[j]);
                        if repulsion_k > 0.0 && surface_pair {
                            let r = nb.r_ij.norm();
                            if r < repulsion_r0 && r > 0.0 {
                                // Spring K(r₀ − r) and a dashpot −c (uᵢ − uⱼ)·e on the pair's normal
                                // relative velocity, c = ζ √(2K) against a fluid particle (both move:
                                // the relative oscillator has ω² = 2K) and ζ 2√K against a boundary one.
                                let e = nb.r_ij / r;
                                let c = if j < nf {
                                    damping_fluid
                                } else {
                                    damping_boundary
                                };
                                let closing = (velocity[i] - velocity[j]).dot(&e);
                                let push = e * (repulsion_k * (repulsion_r0 - r) - c * closing);
                                a += push;
                                if j >= body_start {
                                    contact_body += push;
                                }
                            }
                        }
                    }
                }
                (a, viscous_body, contact_body)
            })
            .collect();
        let accelerations: Vec<Vector2<f64>> = parts.iter().map(|p| p.0).collect();
        let viscous_from_body: Vec<Vector2<f64>> = parts.iter().map(|p| p.1).collect();
        let contact_from_body: Vec<Vector2<f64>> = parts.iter().map(|p| p.2).collect();
        let mut predicted: Vec<Vector2<f64>> = Vec::with_capacity(n);
        predicted.extend((0..nf).map(|i| velocity[i] + accelerations[i] * dt));
        // Boundary particles take gravity in the prediction too; the Neumann condition then removes
        // g − a_w, which leaves them at their own velocity (see the module notes of pressure_poisson).
        predicted.extend((nf..n).map(|w| velocity[w] + g * dt));

        // 4. Divergence of u*.
        let divergence: Vec<f64> = (0..nf)
            .into_par_iter()
            .map(|i| {
                let mut d = 0.0;
                for nb in fluid_nl.of(i) {
                    d += volume * nb.dw * (predicted[nb.j as usize] - predicted[i]).dot(&nb.r_ij);
                }
                d
            })
            .collect();

        // 5. Pressure Poisson system. A cluster cut off from the free surface keeps its last pressure
        // (given, not solved), so the system stays non-singular.
        let mut dirichlet = free_surface.clone();
        let mut dirichlet_pressure = surface_pressure.clone();
        let previous_gradient = numerics
            .laplacian_correction
            .then_some(st.pressure_gradient.as_slice());
        let assemble_with = |dirichlet: &[bool], values: &[f64]| {
            assemble(&PoissonInputs {
                fluid_count: nf,
                particle_count: n,
                fluid_neighbours: &fluid_nl,
                boundary_neighbours: &boundary_nl,
                dirichlet,
                divergence: &divergence,
                density: &density,
                rest_density: rho0,
                volume,
                eta_squared: eta_sq,
                dt,
                density_invariance: numerics.density_invariance,
                dirichlet_pressure: values,
                previous_gradient,
            })
        };
        let mut system = assemble_with(&dirichlet, &dirichlet_pressure);
        let cut_off: Vec<usize> = system
            .unanchored_particles()
            .into_iter()
            .filter(|&p| p < nf)
            .collect();
        if !cut_off.is_empty() {
            for &p in &cut_off {
                dirichlet[p] = true;
                dirichlet_pressure[p] = st.particles.pressure[p];
            }
            system = assemble_with(&dirichlet, &dirichlet_pressure);
        }
        let body = st.body.clone();
        let motion = body.as_ref().map(|b| b.motion);
        // The body's acceleration in the first solve: prescribed, zero when fixed, and for a free body the
        // last step's, which the correction below changes by a little (so the warm start is close).
        let known_linear = match (&body, motion) {
            (Some(b), Some(BodyMotion::Prescribed)) => {
                b.kinematics.map_or(Vector2::zeros(), |k| k.acceleration)
            }
            (Some(b), Some(BodyMotion::Free)) => b.acceleration,
            _ => Vector2::zeros(),
        };
        let offsets_now: Vec<Vector2<f64>> = (body_start..n)
            .map(|w| positions[w] - body.as_ref().map_or(Vector2::zeros(), |b| b.center))
            .collect();
        let g_minus_a = |w: usize| -> Vector2<f64> {
            if w >= body_start {
                let b = body.as_ref().expect("body particles imply a body");
                g - b.point_acceleration(offsets_now[w - body_start], known_linear)
            } else {
                g
            }
        };
        let rhs = system.right_hand_side(nf, rho0, true, g_minus_a);
        let mut solution: Vec<f64> = system
            .particle_of
            .iter()
            .map(|&p| st.particles.pressure[p as usize])
            .collect();
        // ILU(0) in strips: the unknowns within half a kernel support of a cut between strips are that
        // cut's separator (block_ilu), so the strips' interiors are factored and swept in parallel.
        let strips = numerics.ilu_blocks;
        let class_of_row: Vec<u32> = system
            .particle_of
            .iter()
            .map(|&p| {
                block_ilu::class_of(
                    positions[p as usize].x,
                    self.scene.basin.width,
                    strips,
                    0.5 * kernels.search_radius(),
                )
            })
            .collect();
        let preconditioner = Preconditioner::with_strips(
            numerics.preconditioner,
            &system.matrix,
            &class_of_row,
            strips,
        );
        // Solves the system for one right-hand side (warm start in `x`); a solve that does not converge
        // stops the step with the figures.
        let solve = |rhs: &[f64], x: &mut [f64], tolerance: f64| -> Result<u64, SimulationError> {
            let report = bicgstab::solve(
                &system.matrix,
                &preconditioner,
                rhs,
                x,
                tolerance,
                numerics.ppe_max_iterations,
            );
            if report.converged {
                Ok(report.iterations as u64)
            } else {
                Err(SimulationError::PressureNotConverged {
                    time,
                    iterations: report.iterations,
                    residual: report.relative_residual,
                    tolerance,
                })
            }
        };
        let mut iterations = solve(&rhs, &mut solution, numerics.ppe_tolerance)?;

        // Body load from a pressure field: −Σ p_s n ΔΓ over the outer ring, with the pressure carried from the
        // ring (at r − dx/2) to the surface by the Neumann gradient ρ₀(g − a).
        let ring: Vec<usize> = (body_start..n)
            .filter(|&w| st.particles.layer[w] == 0)
            .collect();
        let arc = body
            .as_ref()
            .map_or(0.0, |b| 2.0 * PI * b.radius / ring.len().max(1) as f64);
        let surface_force = |field: &[f64], gma: &dyn Fn(usize) -> Vector2<f64>| -> Vector2<f64> {
            let b = body.as_ref().expect("only called with a body");
            let mut f = Vector2::zeros();
            for &w in &ring {
                let u = system.unknown_of[w];
                if u == NOT_AN_UNKNOWN {
                    continue;
                }
                let normal = st.particles.normal[w];
                let lever = b.radius - offsets_now[w - body_start].norm();
                let p_surface = field[u as usize] + rho0 * gma(w).dot(&(normal * lever));
                f -= normal * (p_surface * arc);
            }
            f
        };
        let reaction = |part: &[Vector2<f64>]| {
            let fx = ordered_sum(nf, |i| -rho0 * volume * part[i].x);
            let fy = ordered_sum(nf, |i| -rho0 * volume * part[i].y);
            Vector2::new(fx, fy)
        };
        let viscous_force = if body.is_some() && nu > 0.0 {
            // Reaction of the body-particle part of the fluid's viscous acceleration.
            reaction(&viscous_from_body)
        } else {
            Vector2::zeros()
        };
        // Reaction of the repulsion of free-surface particles off the body, counted with the pressure.
        let contact_force = if body.is_some() && repulsion_k > 0.0 {
            reaction(&contact_from_body)
        } else {
            Vector2::zeros()
        };

        let mut linear_acceleration = known_linear;
        let free = motion == Some(BodyMotion::Free);
        let estimate = motion == Some(BodyMotion::Prescribed) && self.estimate_added_mass_now;
        if free || estimate {
            let b = body
                .as_ref()
                .expect("free or prescribed motion implies a body");
            // The pressure is affine in the body's acceleration a: p(a) = p(a₀) + (a − a₀)·(pₓ, p_y), with a₀
            // the acceleration of the first solve. Solve for the responses pₓ, p_y (warm-started) and close
            // Newton's law (m + M) a = F(a₀) + M a₀ + m g implicitly, with M the added-mass matrix: stable at
            // any mass ratio (no explicit-coupling instability). A free body re-solves the responses every
            // `numerics.added_mass_refresh` steps and reuses them in between: they follow the wetted
            // geometry, which a step changes by a fraction of dx, and enter only multiplied by a − a₀.
            let refresh_every = numerics.added_mass_refresh.max(1) as u64;
            let refresh = !free || st.steps % refresh_every == 0;
            let mut responses = [Vec::new(), Vec::new()];
            let mut response_forces = [Vector2::zeros(); 2];
            for (axis, response) in responses.iter_mut().enumerate() {
                let unit = if axis == 0 {
                    Vector2::new(1.0, 0.0)
                } else {
                    Vector2::new(0.0, 1.0)
                };
                let gma = |w: usize| {
                    if w >= body_start {
                        -unit
                    } else {
                        Vector2::zeros()
                    }
                };
                let rhs_axis = system.right_hand_side(nf, rho0, false, gma);
                let stored = if axis == 0 {
                    &st.response_x
                } else {
                    &st.response_y
                };
                // A prescribed body's first estimate starts from zero.
                let mut x: Vec<f64> = system
                    .particle_of
                    .iter()
                    .map(|&p| stored.get(p as usize).copied().unwrap_or(0.0))
                    .collect();
                if refresh {
                    // A free body needs the responses only to close Newton's law (see `response_tolerance`); a
                    // prescribed body reports them as its added mass.
                    let tolerance = if free {
                        numerics.response_tolerance
                    } else {
                        numerics.ppe_tolerance
                    };
                    iterations += solve(&rhs_axis, &mut x, tolerance)?;
                }
                response_forces[axis] = surface_force(&x, &gma);
                *response = x;
            }
            let base_force = surface_force(&solution, &g_minus_a);
            let added = Matrix2::new(
                -response_forces[0].x,
                -response_forces[1].x,
                -response_forces[0].y,
                -response_forces[1].y,
            );
            // The added mass of a body is symmetric positive semi-definite. With only a few ring particles
            // wet (a light cylinder at the surface) the discrete response can lose that (the carry of the
            // ring pressure to the surface dominates), and a negative eigenvalue near −m would make the
            // coupling blow up: use the symmetric part with its negative eigenvalues set to zero.
            let added = physical_added_mass(added);
            let system_matrix = Matrix2::identity() * b.mass + added;
            let load =
                base_force + added * known_linear + viscous_force + contact_force + g * b.mass;
            if free {
                let a = system_matrix
                    .try_inverse()
                    .map(|inv| inv * load)
                    .ok_or_else(|| SimulationError::NonFinite {
                        time,
                        what: "singular body mass matrix".into(),
                    })?;
                let change = a - known_linear;
                for (u, value) in solution.iter_mut().enumerate() {
                    *value += change.x * responses[0][u] + change.y * responses[1][u];
                }
                linear_acceleration = a;
            }
            if refresh {
                // Kept for the next warm start (and, for a prescribed body, the next estimate).
                let mut rx = vec![0.0; n];
                let mut ry = vec![0.0; n];
                for (u, &p) in system.particle_of.iter().enumerate() {
                    rx[p as usize] = responses[0][u];
                    ry[p as usize] = responses[1][u];
                }
                st.response_x = rx;
                st.response_y = ry;
            }
            if let Some(body) = st.body.as_mut() {
                body.added_mass = [
                    [added[(0, 0)], added[(0, 1)]],
                    [added[(1, 0)], added[(1, 1)]],
                ];
            }
        }

        // Pressures back onto the particles.
        let mut pressure = vec![0.0; n];
        pressure[..nf].copy_from_slice(&dirichlet_pressure);
        for (u, &p) in system.particle_of.iter().enumerate() {
            pressure[p as usize] = solution[u];
        }
        let final_gma = |w: usize| -> Vector2<f64> {
            if w >= body_start {
                let b = body.as_ref().expect("body particles imply a body");
                g - b.point_acceleration(offsets_now[w - body_start], linear_acceleration)
            } else {
                g
            }
        };
        let pressure_load = if body.is_some() {
            surface_force(&solution, &final_gma) + contact_force
        } else {
            Vector2::zeros()
        };
        let torque = if body.is_some() && nu > 0.0 {
            ordered_sum(nf, |i| {
                let r = positions[i] - body.as_ref().map_or(Vector2::zeros(), |b| b.center);
                let f = -viscous_from_body[i] * (rho0 * volume);
                r.x * f.y - r.y * f.x
            })
        } else {
            0.0
        };

        // 6. Correction and move.
        let grad_p =
            pressure_gradient(numerics.pressure_gradient, &fluid_nl, &pressure, volume, nf);
        let new_velocity: Vec<Vector2<f64>> = (0..nf)
            .into_par_iter()
            .map(|i| predicted[i] - grad_p[i] * (dt / rho0))
            .collect();
        let max_acceleration = (0..nf)
            .into_par_iter()
            .map(|i| (new_velocity[i] - st.particles.velocity[i]).norm() / dt)
            .reduce(|| 0.0, f64::max);
        st.particles.velocity[..nf].copy_from_slice(&new_velocity);
        for (x, v) in st.particles.position[..nf].iter_mut().zip(&new_velocity) {
            *x += v * dt;
        }
        st.particles.pressure = pressure;
        st.pressure_gradient = grad_p;

        // 7. The body.
        if let Some(b) = st.body.as_mut() {
            match b.motion {
                BodyMotion::Free => {
                    // Constant acceleration over the step, x += v Δt + ½ a Δt² (the path an FMU master's
                    // kinematics follow too): exact in free fall, where the symplectic x += v_new Δt
                    // gains ½ g Δt per unit time (1.6 mm over the reference's 0.32 s fall at Δt = 1 ms).
                    b.acceleration = linear_acceleration;
                    b.center += b.velocity * dt + linear_acceleration * (0.5 * dt * dt);
                    b.velocity += linear_acceleration * dt;
                    b.angular_acceleration = torque / b.inertia;
                    b.angle += b.angular_velocity * dt + 0.5 * b.angular_acceleration * dt * dt;
                    b.angular_velocity += b.angular_acceleration * dt;
                }
                BodyMotion::Prescribed => {
                    if let Some(k) = b.kinematics {
                        b.center = k.position_at(time + dt);
                        b.velocity = k.velocity_at(time + dt);
                        b.acceleration = k.acceleration;
                    }
                }
                BodyMotion::Fixed => {}
            }
            for k in 0..b.offsets.len() {
                let offset = b.rotated_offset(k);
                st.particles.position[body_start + k] = b.center + offset;
                st.particles.velocity[body_start + k] = b.point_velocity(offset);
                st.particles.normal[body_start + k] = if offset.norm() > 0.0 {
                    offset / offset.norm()
                } else {
                    Vector2::new(0.0, 1.0)
                };
            }
            st.body_load = BodyLoad {
                pressure: pressure_load,
                viscous: viscous_force,
                torque,
            };
            check_inside(b.center, b.radius, self.scene.basin.width, time + dt)?;
        }

        // 8. Shifting.
        if numerics.shifting && numerics.shifting_coefficient > 0.0 {
            let w_dx = kernels.smoothing.value(self.dx);
            let shifts = shift_displacements(
                &ShiftParameters {
                    coefficient: numerics.shifting_coefficient,
                    h,
                    dt,
                    volume,
                    max_fraction_of_travel: numerics.shifting_max,
                    w_dx,
                },
                &kernels.smoothing,
                &fluid_nl,
                &st.particles.position,
                &st.particles.velocity,
                &near_surface,
                nf,
            );
            for (i, s) in shifts.iter().enumerate() {
                st.particles.position[i] += s;
            }
        }

        // 9. Safety net at the wall lines, and sanity.
        let width = self.scene.basin.width;
        for i in 0..nf {
            let p = &mut st.particles.position[i];
            let v = &mut st.particles.velocity[i];
            if !(p.x.is_finite() && p.y.is_finite() && v.x.is_finite() && v.y.is_finite()) {
                return Err(SimulationError::NonFinite {
                    time: time + dt,
                    what: format!("fluid particle {i}"),
                });
            }
            let mut reflected = false;
            if p.x < 0.0 {
                p.x = -p.x;
                v.x = v.x.abs();
                reflected = true;
            }
            if p.x > width {
                p.x = 2.0 * width - p.x;
                v.x = -v.x.abs();
                reflected = true;
            }
            if p.y < 0.0 {
                p.y = -p.y;
                v.y = v.y.abs();
                reflected = true;
            }
            if reflected {
                st.particles_reflected += 1;
            }
        }

        // A fluid particle that ends up inside the body (a sheet thrown onto it) is put back just outside
        // the surface with its inward relative velocity removed, and counted.
        if let Some(b) = st.body.as_ref() {
            let clearance = b.radius + 0.25 * self.dx;
            for i in 0..nf {
                let offset = st.particles.position[i] - b.center;
                let distance = offset.norm();
                if distance < b.radius && distance > 0.0 {
                    let n = offset / distance;
                    st.particles.position[i] = b.center + n * clearance;
                    let surface_velocity = b.point_velocity(n * b.radius);
                    let relative = st.particles.velocity[i] - surface_velocity;
                    let inward = relative.dot(&n);
                    if inward < 0.0 {
                        st.particles.velocity[i] -= n * inward;
                    }
                    st.particles_reflected += 1;
                }
            }
        }
        st.free_surface = free_surface;
        st.max_acceleration = max_acceleration;
        st.time = time + dt;
        st.steps += 1;
        st.last_dt = dt;
        st.last_ppe_iterations = iterations;
        st.ppe_iterations_total += iterations;
        Ok(())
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

/// The nearest symmetric positive semi-definite matrix (in the Frobenius norm) to `m`.
fn physical_added_mass(m: Matrix2<f64>) -> Matrix2<f64> {
    let symmetric = (m + m.transpose()) * 0.5;
    let eigen = symmetric.symmetric_eigen();
    let clipped = eigen.eigenvalues.map(|l| l.max(0.0));
    eigen.eigenvectors * Matrix2::from_diagonal(&clipped) * eigen.eigenvectors.transpose()
}

/// Refuses a cylinder centre that puts it through a wall or the floor.
fn check_inside(
    center: Vector2<f64>,
    radius: f64,
    width: f64,
    time: f64,
) -> Result<(), SimulationError> {
    let reason = if center.y - radius <= 0.0 {
        Some(format!(
            "its bottom (y = {:.4} m) reached the floor",
            center.y - radius
        ))
    } else if center.x - radius <= 0.0 {
        Some("it reached the left wall".to_string())
    } else if center.x + radius >= width {
        Some("it reached the right wall".to_string())
    } else {
        None
    };
    match reason {
        Some(reason) => Err(SimulationError::BodyLeftBasin {
            time,
            x: center.x,
            y: center.y,
            reason,
        }),
        None => Ok(()),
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
