//! Pass 5: the pressure. The Poisson system (assembly), the body's acceleration in its boundary rows,
//! the solve, and the load on the body, for a free body closed with Newton's law through the added mass.

pub mod assembly;
pub mod body_load;
pub mod boundary_rows;
pub mod entry_sample;
pub mod solve;

use super::free_surface::SurfaceDetection;
use super::neighbours::Neighbours;
use super::prediction::Prediction;
use super::{Pass, PassTimings, StepContext};
use crate::error::SimulationError;
use crate::rigid_body::RigidBody;
use crate::scene::BodyForce;
use crate::scene::BodyMotion;
use assembly::{assemble_anchored, PoissonInputs, PressureSystem, NOT_AN_UNKNOWN};
use body_load::{
    added_mass_from_responses, reaction_on_body, viscous_torque, BodyLoad, BodySurface,
    PairwiseBodyForce,
};
use boundary_rows::BodyFrame;
use nalgebra::{Matrix2, Vector2};
use rayon::prelude::*;
use solve::PressureSolver;

/// What the pressure pass reads of the state at the start of the step.
#[derive(Clone, Copy)]
pub struct PreviousStep<'a> {
    /// Normals and boundary layers of all particles.
    pub normals: &'a [Vector2<f64>],
    pub layers: &'a [u8],
    /// Last step's pressure of every particle (the warm start, and the value a cut-off cluster keeps).
    pub pressure: &'a [f64],
    /// Last step's ∇p of each fluid particle (the Laplacian's linear-consistency correction).
    pub gradient: &'a [Vector2<f64>],
    pub body: Option<&'a RigidBody>,
    pub body_start: usize,
    /// Last pressure responses to unit body accelerations along x and y (per particle; empty if none).
    pub responses: [&'a [f64]; 2],
    /// Steps taken so far (a free body re-solves its responses every `added_mass_refresh` of them).
    pub steps: u64,
    /// Fluid particles that separated from the body in the last step (empty: none, or not recorded).
    pub separated: &'a [bool],
}

/// What the pressure pass reads besides the step's constants.
pub struct PressureInputs<'a> {
    pub neighbours: &'a Neighbours,
    pub surface: &'a SurfaceDetection,
    /// ∇·u* of each fluid particle.
    pub divergence: &'a [f64],
    pub prediction: &'a Prediction,
    /// Start-of-step positions of all particles.
    pub positions: &'a [Vector2<f64>],
    pub previous: PreviousStep<'a>,
    pub basin_width: f64,
    /// A prescribed body estimates its added mass in this step.
    pub estimate_added_mass: bool,
    /// The free-surface repulsion is on (its reaction on the body counts with the pressure load).
    pub repulsion_on: bool,
    /// Measure the pairwise pressure load beside the one in use (`probes.pairwise_force`).
    pub measure_pairwise: bool,
}

/// What the pressure pass produces.
pub struct PressureOutcome {
    /// Pressure of every particle (fluid, then boundary), Pa.
    pub pressure: Vec<f64>,
    /// Solver iterations of all solves of the step.
    pub iterations: u64,
    pub body: Option<BodyOutcome>,
    /// Fluid particles separated from the body in this step (kept only with
    /// `numerics.separation_memory`; empty otherwise).
    pub separated: Vec<bool>,
}

/// The body's side of the pressure pass.
pub struct BodyOutcome {
    /// The fluid's load on the body (pressure with contact, viscous, torque).
    pub load: BodyLoad,
    /// The body's linear acceleration: for a free body from Newton's law, else the known one.
    pub linear_acceleration: Vector2<f64>,
    /// The added-mass matrix, when this step computed it (a free body, or an estimate).
    pub added_mass: Option<Matrix2<f64>>,
    /// New pressure responses (per particle) to unit accelerations along x and y, when re-solved.
    pub responses: Option<[Vec<f64>; 2]>,
}

/// Assembles the Poisson system, solves it (BiCGSTAB, warm start from last step's pressure) and
/// measures the load on the body.
///
/// With a body and `numerics.body_separation` the water may leave the body: the fluid particles next to
/// the body whose solved pressure is below the atmosphere's and that air can reach (a chain of such
/// particles from a particle of given pressure, [`separating_particles`]) are given p = 0 and the system
/// is solved again, until no particle separates or after [`MAX_SEPARATION_SOLVES`] solves: a grow-only
/// active set for p ≥ 0 on the wetted surface that air can reach. The Laplacian's rows are an M-matrix,
/// so raising given pressures from below zero to zero raises the solution everywhere and no new
/// suction appears: one re-solve has been enough in every run measured (G&L at dx 5 mm: the same
/// penetration to 1e-5 m with 1, 2, 4 or 8 allowed). Without separation the sheets that run round a
/// cylinder's flanks stay on it and pull it down by suction that grows as dx and Δt shrink
/// (docs/validation.md, "Separation").
pub fn solve_pressure(
    ctx: &StepContext,
    inputs: &PressureInputs,
    timings: &mut PassTimings,
) -> Result<PressureOutcome, SimulationError> {
    let solves = if inputs.previous.body.is_some() && ctx.numerics.body_separation {
        MAX_SEPARATION_SOLVES
    } else {
        1
    };
    let dry = match inputs.previous.body {
        Some(body) if ctx.numerics.dry_body_atmosphere => {
            dry_body_particles(inputs, body, DRY_DISTANCE * ctx.dx)
        }
        _ => Vec::new(),
    };
    let nf = inputs.divergence.len();
    let memory = solves > 1 && ctx.numerics.separation_memory;
    let mut given = GivenPressure {
        dirichlet: inputs.surface.free_surface.clone(),
        pressure: inputs.surface.pressure.clone(),
        dry,
        separated: vec![false; if memory { nf } else { 0 }],
    };
    if memory {
        // Last step's separated water starts separated where it still touches the body.
        let lists = &inputs.neighbours.fluid;
        let body_start = inputs.previous.body_start;
        for (i, _) in (inputs.previous.separated.iter().enumerate()).filter(|(_, &s)| s) {
            let touches = |i: usize| lists.of(i).iter().any(|nb| nb.j as usize >= body_start);
            if i < nf && !given.dirichlet[i] && touches(i) {
                given.dirichlet[i] = true;
                given.pressure[i] = 0.0;
                given.separated[i] = true;
            }
        }
    }
    let mut warm = inputs.previous.pressure.to_vec();
    let mut iterations = 0;
    let mut solve = 1;
    loop {
        let changes = |pressure: &[f64]| {
            let mut flips = separating_particles(inputs, &given.dirichlet, pressure);
            if memory {
                flips.extend(reattaching_particles(ctx, inputs, &given, pressure));
            }
            flips
        };
        let may_separate: Option<&SeparationTest> = (solve < solves).then_some(&changes);
        let (mut outcome, flips) =
            solve_with_given(ctx, inputs, &given, &warm, may_separate, timings)?;
        iterations += outcome.iterations;
        if flips.is_empty() {
            outcome.iterations = iterations;
            outcome.separated = given.separated;
            return Ok(outcome);
        }
        for i in flips {
            // Without memory every flip is water separating (nothing returns).
            let returns = memory && given.separated[i];
            given.dirichlet[i] = !returns;
            given.pressure[i] = if returns {
                inputs.surface.pressure[i]
            } else {
                0.0
            };
            if memory {
                given.separated[i] = !returns;
            }
        }
        warm = outcome.pressure;
        solve += 1;
    }
}

/// Separated particles whose water would be pressed, not pulled, were they free
/// ([`assembly::row_pressure`] > 0 with the solved `pressure`): with `numerics.separation_memory`
/// the water returns to the body there. The active set of p ≥ 0 is then a complementarity condition
/// (given p = 0 only where the row's multiplier says suction) rather than a set grown afresh each step.
fn reattaching_particles(
    ctx: &StepContext,
    inputs: &PressureInputs,
    given: &GivenPressure,
    pressure: &[f64],
) -> Vec<usize> {
    let poisson = poisson_inputs(ctx, inputs, given);
    (0..given.separated.len())
        .filter(|&i| given.separated[i] && assembly::row_pressure(&poisson, i, pressure) > 0.0)
        .collect()
}

/// The fluid particles whose given pressure changes (they separate, or return to the body) given a
/// solved pressure (one value per particle).
type SeparationTest<'a> = dyn Fn(&[f64]) -> Vec<usize> + 'a;

/// Most solves of one step with `numerics.body_separation` (the first and its re-solves).
pub const MAX_SEPARATION_SOLVES: usize = 4;

/// The fluid particles whose pressure is given, not solved for, and that pressure; the body
/// particles that are in air.
struct GivenPressure {
    dirichlet: Vec<bool>,
    pressure: Vec<f64>,
    /// Per body particle (empty: none dry).
    dry: Vec<bool>,
    /// Per fluid particle: given p = 0 because the water separated from the body (kept only with
    /// `numerics.separation_memory`; empty otherwise).
    separated: Vec<bool>,
}

/// A body particle is in air when no fluid particle lies within this many dx of the point of the
/// body's surface nearest to it. Next to a wetted wall the nearest fluid particle is dx/2 to about
/// 1 dx from a surface point (where the circle passes through a lattice site, the site is left out
/// and the next one is a whole dx away): at 1.0 dx the wetted ring particle at the water line of a
/// body held at the surface (its nearest fluid particle 10 mm off at dx = 10 mm) was taken as dry.
pub const DRY_DISTANCE: f64 = 1.5;

/// Ring particles in air (one flag per body particle, false off the ring): the surface point
/// x_c + R n̂ nearest each (n̂ from the centre) has no fluid particle within `distance`. Their arcs
/// of the surface carry the atmosphere's pressure in the body's load ([`BodySurface::force`]), not
/// the Neumann extrapolation p_w = p_f + ρ₀ (g − a_w)·(x_w − x_f),
/// which above the water line continues the hydrostatic gradient into the air: −ρ₀ g d, about
/// −170 Pa two rows above the surface at dx = 10 mm, a suction on the dry part of a floating or
/// entering body that also grows with the body's own upward acceleration (a negative added mass).
/// The fluid's own system keeps the extrapolation: next to the water line it is what makes the
/// pressure gradient of the fluid particles beside the wall consistent (with p = 0 on those rows a
/// body held at the water line stirred still water: kinetic energy 1.7e-2 against 4.1e-4 J/m).
fn dry_body_particles(inputs: &PressureInputs, body: &RigidBody, distance: f64) -> Vec<bool> {
    let nf = inputs.divergence.len();
    let body_start = inputs.previous.body_start;
    let lists = &inputs.neighbours.boundary;
    (body_start..inputs.positions.len())
        .into_par_iter()
        .map(|w| {
            // Only the ring carries the load (`BodySurface`).
            if inputs.previous.layers[w] != 0 {
                return false;
            }
            let offset = inputs.positions[w] - body.center;
            let r = offset.norm();
            if r == 0.0 {
                return false;
            }
            // s − x_w, the way out to the surface; x_f = x_w − r_wf.
            let to_surface = offset * ((body.radius - r) / r);
            !lists
                .of(w - nf)
                .iter()
                .any(|nb| (to_surface + nb.r_ij).norm() <= distance)
        })
        .collect()
}

/// Fluid particles where the water leaves the body in this solve: not given, a body particle in
/// their support and a pressure below the atmosphere's, reached from a given-pressure fluid particle
/// (the free surface, or water already separated) through such particles (a flood fill through the
/// supports: the region of p = 0 grows from the free surface along the body, where air can follow).
fn separating_particles(
    inputs: &PressureInputs,
    dirichlet: &[bool],
    pressure: &[f64],
) -> Vec<usize> {
    let nf = inputs.divergence.len();
    let body_start = inputs.previous.body_start;
    let lists = &inputs.neighbours.fluid;
    let suction: Vec<bool> = (0..nf)
        .into_par_iter()
        .map(|i| {
            !dirichlet[i]
                && pressure[i] < 0.0
                && lists.of(i).iter().any(|nb| nb.j as usize >= body_start)
        })
        .collect();
    let mut separating = vec![false; nf];
    let mut queue: Vec<usize> = (0..nf)
        .filter(|&i| {
            suction[i]
                && lists
                    .of(i)
                    .iter()
                    .any(|nb| (nb.j as usize) < nf && dirichlet[nb.j as usize])
        })
        .collect();
    for &i in &queue {
        separating[i] = true;
    }
    while let Some(i) = queue.pop() {
        for nb in lists.of(i) {
            let j = nb.j as usize;
            if j < nf && suction[j] && !separating[j] {
                separating[j] = true;
                queue.push(j);
            }
        }
    }
    (0..nf).filter(|&i| separating[i]).collect()
}

/// The Poisson system's inputs with the given pressures `dirichlet` / `dirichlet_pressure`.
fn poisson_inputs<'a>(
    ctx: &StepContext,
    inputs: &'a PressureInputs,
    given: &'a GivenPressure,
) -> PoissonInputs<'a> {
    let dirichlet = &given.dirichlet;
    let dirichlet_pressure = &given.pressure;
    let numerics = ctx.numerics;
    PoissonInputs {
        fluid_count: inputs.divergence.len(),
        particle_count: inputs.positions.len(),
        fluid_neighbours: &inputs.neighbours.fluid,
        boundary_neighbours: &inputs.neighbours.boundary,
        dirichlet,
        divergence: inputs.divergence,
        density: &inputs.surface.density,
        rest_density: ctx.rest_density,
        volume: ctx.volume,
        eta_squared: ctx.eta_squared,
        dt: ctx.dt,
        density_invariance: numerics.density_invariance,
        dirichlet_pressure,
        previous_gradient: numerics
            .laplacian_correction
            .then_some(inputs.previous.gradient),
        exposed_from: match inputs.previous.body {
            Some(_) if numerics.body_separation => inputs.previous.body_start,
            _ => inputs.positions.len(),
        },
    }
}

/// One assembly, solve and body load with the given pressures of `given`, warm-started from `warm`
/// (one value per particle), and the particles that separate in it when `may_separate` looks for them
/// (empty: this solve is the step's last).
///
/// A solve that may be followed by another (separation) closes a free body's Newton's law with the
/// stored pressure responses: it only decides which particles separate. The step's last solve
/// re-solves the responses when they are due (`numerics.added_mass_refresh`), so a step pays for one
/// pair of response solves however many times separation re-solves its pressure.
fn solve_with_given(
    ctx: &StepContext,
    inputs: &PressureInputs,
    given: &GivenPressure,
    warm: &[f64],
    may_separate: Option<&SeparationTest>,
    timings: &mut PassTimings,
) -> Result<(PressureOutcome, Vec<usize>), SimulationError> {
    let nf = inputs.divergence.len();
    let n = inputs.positions.len();
    let numerics = ctx.numerics;
    let (system, _, dirichlet_pressure) = timings.time(Pass::PressureAssembly, || {
        let poisson = poisson_inputs(ctx, inputs, given);
        assemble_anchored(&poisson, inputs.previous.pressure)
    });
    let previous = inputs.previous;
    let frame = previous
        .body
        .map(|b| BodyFrame::new(b, inputs.positions, previous.body_start, ctx.gravity));
    let known_linear = frame
        .as_ref()
        .map_or(Vector2::zeros(), |f| f.known_acceleration());
    let (solver, mut solution, mut iterations) = timings.time(Pass::PressureSolve, || {
        let rhs = system.right_hand_side(nf, ctx.rest_density, true, |w| {
            frame
                .as_ref()
                .map_or(ctx.gravity, |f| f.g_minus_a(w, known_linear))
        });
        let mut solution: Vec<f64> = system
            .particle_of
            .iter()
            .map(|&p| warm[p as usize])
            .collect();
        let solver = PressureSolver::new(
            &system,
            inputs.positions,
            inputs.basin_width,
            ctx.kernels.search_radius(),
            numerics,
            ctx.time,
        );
        let iterations = solver.solve(&rhs, &mut solution, numerics.ppe_tolerance)?;
        Ok::<_, SimulationError>((solver, solution, iterations))
    })?;
    // Pressures back onto the particles.
    let pressure_of = |solution: &[f64]| {
        let mut pressure = vec![0.0; n];
        pressure[..nf].copy_from_slice(&dirichlet_pressure);
        for (u, &p) in system.particle_of.iter().enumerate() {
            pressure[p as usize] = solution[u];
        }
        pressure
    };
    let Some(frame) = &frame else {
        let pressure = pressure_of(&solution);
        let separating = may_separate.map_or(Vec::new(), |f| f(&pressure));
        let outcome = PressureOutcome {
            pressure,
            iterations,
            body: None,
            separated: Vec::new(),
        };
        return Ok((outcome, separating));
    };
    let coupling = timings.time(Pass::BodyLoad, || {
        let pairwise = (inputs.measure_pairwise || numerics.body_force == BodyForce::Pairwise)
            .then(|| {
                let fluid = &inputs.neighbours.fluid;
                PairwiseBodyForce::new(fluid, nf, previous.body_start, ctx.volume)
            });
        BodyCoupling {
            ctx,
            inputs,
            system: &system,
            solver: &solver,
            frame,
            surface: BodySurface::new(
                previous.layers,
                previous.body_start,
                frame.body.radius,
                &given.dry,
            ),
            pairwise,
            dirichlet_pressure: &dirichlet_pressure,
        }
    });
    let due = responses_due(ctx, inputs, frame.body);
    // Without stored responses (a free body's first step in the water) even a provisional solve
    // solves them: closing Newton's law without the added mass would be the explicit coupling.
    let stored = !previous.responses[0].is_empty();
    let provisional = may_separate.is_some() && stored;
    let base = provisional.then(|| solution.clone());
    let mut body = timings.time(Pass::BodyLoad, || {
        body_outcome(
            &coupling,
            &mut solution,
            &mut iterations,
            due && !provisional,
        )
    })?;
    let mut pressure = pressure_of(&solution);
    let separating = may_separate.map_or(Vec::new(), |f| f(&pressure));
    if let Some(base) = base.filter(|_| separating.is_empty() && due) {
        // The step's last solve: close Newton's law again with fresh responses.
        solution = base;
        body = timings.time(Pass::BodyLoad, || {
            body_outcome(&coupling, &mut solution, &mut iterations, true)
        })?;
        pressure = pressure_of(&solution);
    }
    let outcome = PressureOutcome {
        pressure,
        iterations,
        body: Some(body),
        separated: Vec::new(),
    };
    Ok((outcome, separating))
}

/// Whether this step re-solves the body's pressure responses to its acceleration: a free body every
/// `numerics.added_mass_refresh` steps, a prescribed body whenever it estimates its added mass.
fn responses_due(ctx: &StepContext, inputs: &PressureInputs, body: &RigidBody) -> bool {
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
fn body_outcome(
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
    if free || estimate {
        let (responses, response_forces) = coupling.responses(refresh, free, iterations)?;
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
struct BodyCoupling<'a> {
    ctx: &'a StepContext<'a>,
    inputs: &'a PressureInputs<'a>,
    system: &'a PressureSystem,
    solver: &'a PressureSolver<'a>,
    frame: &'a BodyFrame<'a>,
    surface: BodySurface,
    /// The fluid–body pairs, with `numerics.body_force = "pairwise"` or `probes.pairwise_force`.
    pairwise: Option<PairwiseBodyForce>,
    /// The given pressure of each fluid particle (the free surface and cut-off clusters).
    dirichlet_pressure: &'a [f64],
}

impl BodyCoupling<'_> {
    /// The body's pressure load from `field` (one value per unknown), solved with g − a_w = `gma(w)`;
    /// `with_given` adds the given pressures of the Dirichlet particles (not for a response field).
    fn force(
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
    fn pairwise_force(&self, field: &[f64], with_given: bool) -> Vector2<f64> {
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
    fn responses(
        &self,
        refresh: bool,
        free: bool,
        iterations: &mut u64,
    ) -> Result<Responses, SimulationError> {
        let (ctx, inputs) = (self.ctx, self.inputs);
        let body_start = inputs.previous.body_start;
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
                // A free body needs the responses only to close Newton's law (see
                // `response_tolerance`); a prescribed body reports them as its added mass.
                let tolerance = if free {
                    ctx.numerics.response_tolerance
                } else {
                    ctx.numerics.ppe_tolerance
                };
                let nf = inputs.divergence.len();
                let rhs = self
                    .system
                    .right_hand_side(nf, ctx.rest_density, false, gma);
                iterations = self.solver.solve(&rhs, &mut x, tolerance)?;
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

    /// A field of one value per unknown as one value per particle (zero where not an unknown).
    fn per_particle(&self, field: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.inputs.positions.len()];
        for (u, &p) in self.system.particle_of.iter().enumerate() {
            out[p as usize] = field[u];
        }
        out
    }
}
