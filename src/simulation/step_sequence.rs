//! One projection step: the passes of [`crate::step`] in order, each timed, then the state records it.

use super::{Simulation, SimulationState};
use crate::error::SimulationError;
use crate::step::body::move_body;
use crate::step::correction::{correct_velocities, move_particles, Correction};
use crate::step::divergence::velocity_divergence;
use crate::step::energy_budget::{BudgetProbe, MovingPass};
use crate::step::free_surface::{detect_free_surface, BodyDisc, SurfaceDetection};
use crate::step::neighbours::{find_neighbours, Neighbours};
use crate::step::prediction::{predict_velocities, repulsion_accelerations, Prediction, Repulsion};
use crate::step::pressure::{solve_pressure, PressureInputs, PressureOutcome};
use crate::step::safety::apply_safety_net;
use crate::step::shifting::shift_particles;
use crate::step::{Pass, PassTimings, StepContext};

impl Simulation {
    /// One step: the passes of [`crate::step`] in order, each timed in [`Self::pass_timings`].
    pub(super) fn step_in_pool(&mut self, dt: f64) -> Result<(), SimulationError> {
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
}

impl SimulationState {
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
