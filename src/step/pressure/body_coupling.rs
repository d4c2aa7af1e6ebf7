//! The body's side of the pressure pass: its load from the solved field and, for a free body (or a
//! prescribed body's estimate), the pressure responses to unit accelerations, the added mass and
//! Newton's law closed through it.

use super::assembly::{PressureSystem, NOT_AN_UNKNOWN};
use super::body_load::{
    added_mass_from_responses, reaction_on_body, viscous_torque, BodyLoad, BodySurface,
    PairwiseBodyForce,
};
use super::bordered_system::solve_bordered;
use super::boundary_rows::BodyFrame;
use super::separation::GivenPressure;
use super::solve::PressureSolver;
use super::{BodyOutcome, PressureInputs};
use crate::error::SimulationError;
use crate::rigid_body::RigidBody;
use crate::scene::{BodyCoupling as BodyCouplingChoice, BodyForce, BodyMotion};
use crate::step::StepContext;
use nalgebra::{Matrix2, Vector2};

/// Whether this step re-solves the body's pressure responses to its acceleration: a free body every
/// `numerics.added_mass_refresh` steps, a prescribed body whenever it estimates its added mass.
pub fn responses_due(ctx: &StepContext, inputs: &PressureInputs, body: &RigidBody) -> bool {
    match body.motion {
        BodyMotion::Free => {
            let refresh_every = ctx.numerics.added_mass_refresh.max(1) as u64;
            inputs.previous.steps % refresh_every == 0
        }
        BodyMotion::Prescribed => inputs.estimate_added_mass,
        BodyMotion::Fixed => false,
    }
}

/// The body's load from the solved field and, for a free body (or a prescribed body's estimate), the
/// added-mass responses and Newton's law.
///
/// The pressure is affine in the body's acceleration a: p(a) = p(a₀) + (a − a₀)·(pₓ, p_y), with a₀ the
/// acceleration of the first solve. Solve for the responses pₓ, p_y (warm-started) and close Newton's law
/// (m + M) a = F(a₀) + M a₀ + F_visc + F_contact + m g implicitly, with M the added-mass matrix: stable
/// at any mass ratio (no explicit-coupling instability). A free body re-solves the responses every
/// `numerics.added_mass_refresh` steps and reuses them in between: they follow the wetted geometry,
/// which a step changes by a fraction of dx, and enter only multiplied by a − a₀.
///
/// With `numerics.body_coupling = "bordered"` a free body's acceleration comes instead from one solve of
/// the pressure bordered by Newton's law ([`solve_bordered`]), from `solution` as the warm start (no
/// solve before); the added mass is then that of the stored responses (re-solved by
/// [`BodyCoupling::refresh_responses`] when due, after the step's last solve).
pub fn body_outcome(
    coupling: &BodyCoupling,
    solution: &mut [f64],
    iterations: &mut u64,
    refresh: bool,
) -> Result<BodyOutcome, SimulationError> {
    let (ctx, inputs, frame) = (coupling.ctx, coupling.inputs, coupling.frame);
    let b = frame.body;
    let prediction = inputs.prediction;
    let viscous_force = if ctx.viscosity > 0.0 {
        reaction_on_body(&prediction.viscous_from_body, ctx.rest_density, ctx.volume)
    } else {
        Vector2::zeros()
    };
    // The repulsion of free-surface particles off the body, counted with the pressure.
    let contact_force = if inputs.repulsion_on {
        reaction_on_body(&prediction.contact_from_body, ctx.rest_density, ctx.volume)
    } else {
        Vector2::zeros()
    };
    let known_linear = frame.known_acceleration();
    let mut linear_acceleration = known_linear;
    let free = b.motion == BodyMotion::Free;
    let estimate = b.motion == BodyMotion::Prescribed && inputs.estimate_added_mass;
    let mut added_mass = None;
    let mut new_responses = None;
    if free && ctx.numerics.body_coupling == BodyCouplingChoice::Bordered {
        let (_, response_forces) = coupling.responses(false, iterations)?;
        let added = added_mass_from_responses(response_forces);
        let other = viscous_force + contact_force + ctx.gravity * b.mass;
        linear_acceleration =
            solve_bordered(coupling, solution, known_linear, added, other, iterations)?;
        added_mass = Some(added);
    } else if free || estimate {
        let (responses, response_forces) = coupling.responses(refresh, iterations)?;
        let base_force = coupling.force(solution, true, &|w| frame.g_minus_a(w, known_linear));
        let added = added_mass_from_responses(response_forces);
        if free {
            let load = base_force
                + added * known_linear
                + viscous_force
                + contact_force
                + ctx.gravity * b.mass;
            let a = (Matrix2::identity() * b.mass + added)
                .try_inverse()
                .map(|inv| inv * load)
                .ok_or_else(|| SimulationError::NonFinite {
                    time: ctx.time,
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
            new_responses = Some(responses.map(|r| coupling.per_particle(&r)));
        }
        added_mass = Some(added);
    }
    let gma = |w: usize| frame.g_minus_a(w, linear_acceleration);
    let pressure_load = coupling.force(solution, true, &gma) + contact_force;
    let pressure_pairwise = coupling.pairwise.as_ref().map_or(Vector2::zeros(), |_| {
        coupling.pairwise_force(solution, true) + contact_force
    });
    let torque = if ctx.viscosity > 0.0 {
        let (rho0, volume) = (ctx.rest_density, ctx.volume);
        let positions = inputs.positions;
        viscous_torque(
            &prediction.viscous_from_body,
            positions,
            b.center,
            rho0,
            volume,
        )
    } else {
        0.0
    };
    Ok(BodyOutcome {
        load: BodyLoad {
            pressure: pressure_load,
            viscous: viscous_force,
            torque,
            pressure_pairwise,
        },
        linear_acceleration,
        added_mass,
        responses: new_responses,
    })
}

/// The pressure responses to unit body accelerations along x and y (one value per unknown), and the
/// forces they put on the body.
type Responses = ([Vec<f64>; 2], [Vector2<f64>; 2]);

/// What the body's side of the pressure pass works with: the step, the system and its solver, the body.
pub struct BodyCoupling<'a> {
    pub ctx: &'a StepContext<'a>,
    pub inputs: &'a PressureInputs<'a>,
    pub system: &'a PressureSystem,
    pub solver: &'a PressureSolver<'a>,
    pub frame: &'a BodyFrame<'a>,
    pub surface: BodySurface,
    /// The fluid–body pairs, with `numerics.body_force = "pairwise"` or `probes.pairwise_force`.
    pub pairwise: Option<PairwiseBodyForce>,
    /// The given pressure of each fluid particle (the free surface and cut-off clusters).
    pub dirichlet_pressure: &'a [f64],
}

impl<'a> BodyCoupling<'a> {
    /// The body's side of one solve of `system` (solved by `solver`) with the given pressures of
    /// `given` (`dirichlet_pressure` per fluid particle, as the assembly anchored them): the ring's
    /// surface without its dry particles, and the fluid–body pairs when the pairwise load is wanted.
    pub fn new(
        ctx: &'a StepContext<'a>,
        inputs: &'a PressureInputs<'a>,
        system: &'a PressureSystem,
        solver: &'a PressureSolver<'a>,
        frame: &'a BodyFrame<'a>,
        given: &GivenPressure,
        dirichlet_pressure: &'a [f64],
    ) -> Self {
        let previous = &inputs.previous;
        let numerics = ctx.numerics;
        let nf = inputs.divergence.len();
        let pairwise = (inputs.measure_pairwise || numerics.body_force == BodyForce::Pairwise)
            .then(|| {
                let fluid = &inputs.neighbours.fluid;
                PairwiseBodyForce::new(fluid, nf, previous.body_start, ctx.volume)
            });
        let surface = BodySurface::new(
            previous.layers,
            previous.body_start,
            frame.body.radius,
            &given.dry,
        );
        BodyCoupling {
            ctx,
            inputs,
            system,
            solver,
            frame,
            surface,
            pairwise,
            dirichlet_pressure,
        }
    }

    /// The body's pressure load from `field` (one value per unknown), solved with g − a_w = `gma(w)`;
    /// `with_given` adds the given pressures of the Dirichlet particles (not for a response field).
    pub fn force(
        &self,
        field: &[f64],
        with_given: bool,
        gma: &dyn Fn(usize) -> Vector2<f64>,
    ) -> Vector2<f64> {
        if self.ctx.numerics.body_force == BodyForce::Pairwise {
            return self.pairwise_force(field, with_given);
        }
        let normals = self.inputs.previous.normals;
        let rho0 = self.ctx.rest_density;
        self.surface
            .force(self.system, field, normals, self.frame, rho0, gma)
    }

    /// The pairwise load ([`PairwiseBodyForce`]) of `field` (one value per unknown, with the given
    /// pressures of the Dirichlet particles when `with_given`).
    pub fn pairwise_force(&self, field: &[f64], with_given: bool) -> Vector2<f64> {
        let pairwise = self.pairwise.as_ref().expect("built for pairwise forces");
        let nf = self.inputs.divergence.len();
        pairwise.force(|k| match self.system.unknown_of[k] {
            NOT_AN_UNKNOWN if with_given && k < nf => self.dirichlet_pressure[k],
            NOT_AN_UNKNOWN => 0.0,
            u => field[u as usize],
        })
    }

    /// The pressure responses pₓ, p_y to unit body accelerations along x and y (their rows carry
    /// g − a_w = −e on the body and nothing else), warm-started from the stored ones and re-solved when
    /// `refresh`, and the forces they put on the body.
    fn responses(&self, refresh: bool, iterations: &mut u64) -> Result<Responses, SimulationError> {
        let (ctx, inputs) = (self.ctx, self.inputs);
        let body_start = inputs.previous.body_start;
        // The responses try the Jacobi trial only where the main solve did without the multigrid
        // (decided here, before they run side by side: the same for either order of their builds).
        let trial = !self.solver.has_preconditioner();
        // The response to a unit acceleration along `axis`, warm-started, and its solve's iterations.
        let response = |axis: usize| -> Result<(Vec<f64>, Vector2<f64>, u64), SimulationError> {
            let mut unit = Vector2::zeros();
            unit[axis] = 1.0;
            let gma = |w: usize| {
                if w >= body_start {
                    -unit
                } else {
                    Vector2::zeros()
                }
            };
            // A prescribed body's first estimate starts from zero.
            let stored = inputs.previous.responses[axis];
            let mut x: Vec<f64> = (self.system.particle_of.iter())
                .map(|&p| stored.get(p as usize).copied().unwrap_or(0.0))
                .collect();
            let mut iterations = 0;
            if refresh {
                // A free body needs the responses only to close Newton's law, a prescribed body
                // reports their forces as its added mass: in both, `response_tolerance` moves the
                // added mass by far less than its discretisation error (see the key).
                let tolerance = ctx.numerics.response_tolerance;
                let nf = inputs.divergence.len();
                let rhs = self
                    .system
                    .right_hand_side(nf, ctx.rest_density, false, gma);
                // What a free body uses of a response is its force (the added mass) and the field
                // times the change of acceleration within the step, what a prescribed body's estimate
                // reports its force alone (the FMU's `added_mass` and directional derivatives): stop
                // once an iteration moves the force by less than `response_force_tolerance` of it.
                let force_tolerance = ctx.numerics.response_force_tolerance;
                let mut last = self.force(&x, false, &gma);
                let mut enough = |field: &[f64]| {
                    if force_tolerance <= 0.0 {
                        return false;
                    }
                    let force = self.force(field, false, &gma);
                    let moved = (force - last).norm();
                    last = force;
                    moved <= force_tolerance * force.norm()
                };
                iterations =
                    self.solver
                        .solve_until(&rhs, &mut x, tolerance, trial, &mut enough)?;
            }
            let force = self.force(&x, false, &gma);
            Ok((x, force, iterations))
        };
        // The two solves side by side: each is the same arithmetic as alone (every reduction in a fixed
        // order), and at two threads each keeps one thread busy instead of both meeting at the ~50
        // joins of every BiCGSTAB iteration of one solve.
        let (x, y) = rayon::join(|| response(0), || response(1));
        let ((x, force_x, iterations_x), (y, force_y, iterations_y)) = (x?, y?);
        *iterations += iterations_x + iterations_y;
        Ok(([x, y], [force_x, force_y]))
    }

    /// Re-solves the responses (warm-started from the stored ones) and puts their added mass and
    /// fields into `body`: after a bordered solve, which needs them only for the added mass reported
    /// and the next steps' preconditioner.
    pub fn refresh_responses(
        &self,
        body: &mut BodyOutcome,
        iterations: &mut u64,
    ) -> Result<(), SimulationError> {
        let (responses, response_forces) = self.responses(true, iterations)?;
        body.added_mass = Some(added_mass_from_responses(response_forces));
        body.responses = Some(responses.map(|r| self.per_particle(&r)));
        Ok(())
    }

    /// A field of one value per unknown as one value per particle (zero where not an unknown).
    pub fn per_particle(&self, field: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.inputs.positions.len()];
        for (u, &p) in self.system.particle_of.iter().enumerate() {
            out[p as usize] = field[u];
        }
        out
    }
}
