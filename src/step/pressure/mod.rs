//! Pass 5: the pressure. The Poisson system (assembly), the body's acceleration in its boundary rows,
//! the solve, and the load on the body, for a free body closed with Newton's law through the added mass.

pub mod anchoring;
pub mod assembly;
pub mod body_coupling;
pub mod body_load;
pub mod bordered_system;
pub mod boundary_rows;
mod pass_data;
pub mod separation;
pub mod solve;

pub use pass_data::{BodyOutcome, PressureInputs, PressureOutcome, PreviousStep};

use super::{Pass, PassTimings, StepContext};
use crate::error::SimulationError;
use crate::scene::{BodyCoupling as BodyCouplingChoice, BodyMotion};
use crate::solver::preconditioner::Preconditioner;
use anchoring::assemble_anchored;
use assembly::{PoissonInputs, PressureSystem};
use body_coupling::{body_outcome, responses_due, BodyCoupling};
use boundary_rows::BodyFrame;
use nalgebra::Vector2;
use separation::{
    dry_body_particles, reattaching_particles, separating_particles, BodyRing, GivenPressure,
    DRY_DISTANCE, MAX_SEPARATION_SOLVES,
};
use solve::{CarriedPreconditioner, PressureSolver};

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
    let previous = &inputs.previous;
    let dry = match previous.body {
        Some(body) if ctx.numerics.dry_body_atmosphere => {
            let ring = BodyRing {
                positions: inputs.positions,
                layers: previous.layers,
                fluid_count: inputs.divergence.len(),
                body_start: previous.body_start,
                centre: body.center,
                radius: body.radius,
            };
            dry_body_particles(&inputs.neighbours.boundary, &ring, DRY_DISTANCE * ctx.dx)
        }
        _ => Vec::new(),
    };
    let memory = solves > 1 && ctx.numerics.separation_memory;
    let fluid_lists = &inputs.neighbours.fluid;
    let mut given = GivenPressure::at_start(inputs.surface, fluid_lists, previous, dry, memory);
    let mut warm = previous.pressure.to_vec();
    let mut iterations = 0;
    let mut solve = 1;
    let mut carried = None;
    loop {
        let changes = |pressure: &[f64]| {
            let body_start = previous.body_start;
            let mut flips =
                separating_particles(fluid_lists, body_start, &given.dirichlet, pressure);
            if memory {
                let poisson = poisson_inputs(ctx, inputs, &given);
                flips.extend(reattaching_particles(&poisson, &given.separated, pressure));
            }
            flips
        };
        let may_separate: Option<&SeparationTest> = (solve < solves).then_some(&changes);
        let (mut outcome, flips, built) = solve_with_given(
            ctx,
            inputs,
            &given,
            (&warm, carried.as_ref()),
            may_separate,
            timings,
        )?;
        iterations += outcome.iterations;
        if flips.is_empty() {
            outcome.iterations = iterations;
            outcome.separated = given.separated;
            return Ok(outcome);
        }
        given.apply(&flips, &inputs.surface.pressure, memory);
        warm = outcome.pressure;
        // The re-solve takes the hierarchy carried over (solver::multigrid::carry), a free body's and a
        // prescribed body's alike (the one-ulp drift of tests/python/test_libcosim_body.py that once
        // held the latter back was the test's time arithmetic: docs/notes/carried_multigrid.md).
        carried = built;
        solve += 1;
    }
}

/// The fluid particles whose given pressure changes (they separate, or return to the body) given a
/// solved pressure (one value per particle).
type SeparationTest<'a> = dyn Fn(&[f64]) -> Vec<usize> + 'a;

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

/// Whether a free body's bordered solve finds p and a together in the body pass (no plain solve first).
fn bordered_body(ctx: &StepContext, previous: &PreviousStep) -> bool {
    ctx.numerics.body_coupling == BodyCouplingChoice::Bordered
        && previous.body.is_some_and(|b| b.motion == BodyMotion::Free)
}

/// One assembly, solve and body load with the given pressures of `given`, warm-started from `warm`
/// (one value per particle) and preconditioned by the step's last system's, `carried`, carried over
/// where it can be; the particles that separate in it when `may_separate` looks for them (empty: this
/// solve is the step's last), and then this system's preconditioner for the next.
///
/// A solve that may be followed by another (separation) closes a free body's Newton's law with the
/// stored pressure responses: it only decides which particles separate, first at a loose tolerance
/// ([`first_tolerance`]). The step's last solve
/// re-solves the responses when they are due (`numerics.added_mass_refresh`), so a step pays for one
/// pair of response solves however many times separation re-solves its pressure.
fn solve_with_given(
    ctx: &StepContext,
    inputs: &PressureInputs,
    given: &GivenPressure,
    (warm, carried): (&[f64], Option<&CarriedPreconditioner>),
    may_separate: Option<&SeparationTest>,
    timings: &mut PassTimings,
) -> Result<SolveWithGiven, SimulationError> {
    let nf = inputs.divergence.len();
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
    let bordered = bordered_body(ctx, &previous);
    // Without stored responses (a free body's first step in the water) even a provisional solve
    // solves them: closing Newton's law without the added mass would be the explicit coupling.
    let stored = !previous.responses[0].is_empty();
    let provisional = !bordered && may_separate.is_some() && stored && frame.is_some();
    let free = frame
        .as_ref()
        .is_some_and(|f| f.body.motion == BodyMotion::Free);
    let first_tolerance = first_tolerance(numerics, provisional && free);
    let rhs = system.right_hand_side(nf, ctx.rest_density, true, |w| {
        frame
            .as_ref()
            .map_or(ctx.gravity, |f| f.g_minus_a(w, known_linear))
    });
    let first = (!bordered).then_some(first_tolerance);
    let (solver, mut solution, mut iterations) = timings.time(Pass::PressureSolve, || {
        first_solve(ctx, inputs, &system, &rhs, (warm, carried), first)
    })?;
    // Pressures back onto the particles.
    let particles = inputs.positions.len();
    let pressure_of = |x: &[f64]| particle_pressures(&system, x, &dirichlet_pressure, particles);
    let Some(frame) = &frame else {
        let pressure = pressure_of(&solution);
        let separating = may_separate.map_or(Vec::new(), |f| f(&pressure));
        let outcome = PressureOutcome {
            pressure,
            iterations,
            body: None,
            separated: Vec::new(),
        };
        let preconditioner = solver.into_preconditioner();
        return Ok(with_carried(outcome, separating, preconditioner, system));
    };
    let coupling = timings.time(Pass::BodyLoad, || {
        BodyCoupling::new(
            ctx,
            inputs,
            &system,
            &solver,
            frame,
            given,
            &dirichlet_pressure,
        )
    });
    let due = responses_due(ctx, inputs, frame.body);
    let mut base = provisional.then(|| solution.clone());
    let mut body = timings.time(Pass::BodyLoad, || {
        body_outcome(
            &coupling,
            &mut solution,
            &mut iterations,
            due && !provisional,
        )
    })?;
    let mut pressure = pressure_of(&solution);
    let mut separating = may_separate.map_or(Vec::new(), |f| f(&pressure));
    let tighten = separating.is_empty() && first_tolerance > numerics.ppe_tolerance;
    if let Some(loose) = base.take_if(|_| tighten) {
        // None separates at the loose tolerance: tighten, and test again.
        solution = loose;
        iterations += timings.time(Pass::PressureSolve, || {
            solver.solve(&rhs, &mut solution, numerics.ppe_tolerance)
        })?;
        base = Some(solution.clone());
        body = timings.time(Pass::BodyLoad, || {
            body_outcome(&coupling, &mut solution, &mut iterations, false)
        })?;
        pressure = pressure_of(&solution);
        separating = may_separate.map_or(Vec::new(), |f| f(&pressure));
    }
    if bordered && separating.is_empty() && due {
        // The step's last solve: the responses for the added mass reported and the next steps.
        timings.time(Pass::BodyLoad, || {
            coupling.refresh_responses(&mut body, &mut iterations)
        })?;
    }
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
    drop(coupling);
    let preconditioner = solver.into_preconditioner();
    Ok(with_carried(outcome, separating, preconditioner, system))
}

/// The pressure of every particle: the given ones', then each unknown's from `solution`.
fn particle_pressures(
    system: &PressureSystem,
    solution: &[f64],
    given: &[f64],
    particles: usize,
) -> Vec<f64> {
    let mut pressure = vec![0.0; particles];
    pressure[..given.len()].copy_from_slice(given);
    for (u, &p) in system.particle_of.iter().enumerate() {
        pressure[p as usize] = solution[u];
    }
    pressure
}

/// What [`solve_with_given`] gives: the outcome, the particles that separate, and the preconditioner
/// for the re-solve when some do.
type SolveWithGiven = (PressureOutcome, Vec<usize>, Option<CarriedPreconditioner>);

/// The outcome and the particles that separate, with the solver's preconditioner (and its system's
/// matrix) for the step's next system: only when there is one (`separating` not empty), so that a
/// step's last solve frees its hierarchy at once.
fn with_carried(
    outcome: PressureOutcome,
    separating: Vec<usize>,
    preconditioner: Option<Preconditioner>,
    system: PressureSystem,
) -> SolveWithGiven {
    let carried = preconditioner
        .filter(|_| !separating.is_empty())
        .map(|preconditioner| CarriedPreconditioner {
            preconditioner,
            matrix: system.matrix,
            unknown_of: system.unknown_of,
        });
    (outcome, separating, carried)
}

/// The solver of `system` and its solve from `warm` (one value per particle) to `tolerance`; none (0
/// iterations) without a tolerance (a bordered body's, whose pressure is solved with its acceleration).
fn first_solve<'a>(
    ctx: &StepContext,
    inputs: &PressureInputs,
    system: &'a PressureSystem,
    rhs: &[f64],
    (warm, carried): (&[f64], Option<&CarriedPreconditioner>),
    tolerance: Option<f64>,
) -> Result<(PressureSolver<'a>, Vec<f64>, u64), SimulationError> {
    let mut solution: Vec<f64> = (system.particle_of.iter())
        .map(|&p| warm[p as usize])
        .collect();
    let mut solver = PressureSolver::new(
        system,
        inputs.positions,
        inputs.basin_width,
        ctx.kernels.search_radius(),
        ctx.numerics,
        ctx.time,
        inputs.previous.last_iterations,
    );
    if let Some(carried) = carried {
        solver.adopt(carried);
    }
    let iterations = match tolerance {
        Some(tolerance) => solver.solve(rhs, &mut solution, tolerance)?,
        None => 0,
    };
    Ok((solver, solution, iterations))
}

/// The tolerance of a step's first solve of a system. A free body's provisional solve (one that may be
/// followed by another for separation) needs only to tell which particles separate: it is solved to
/// `separation_test_tolerance` first and tightened to `ppe_tolerance` (the same preconditioner, no new
/// set-up) only when none does. A prescribed body's solves keep `ppe_tolerance`: whether one is
/// provisional depends on whether its responses were estimated, that is on an FMU's communication step,
/// and its force must not. Greenhow & Lin at dx 5 mm: 13.45 → 11.71 PPE iterations per step, the
/// penetration within 3.6e-6 m of 1c82bb1 to 0.12 s (1e-2: 1.7e-4 m, not taken).
fn first_tolerance(numerics: &crate::scene::Numerics, provisional: bool) -> f64 {
    match provisional {
        true => numerics
            .ppe_tolerance
            .max(numerics.separation_test_tolerance),
        false => numerics.ppe_tolerance,
    }
}
