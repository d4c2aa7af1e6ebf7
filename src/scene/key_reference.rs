//! The reference table of every scene key: unit and meaning (defaults read from `Scene::default()` and
//! the markdown of docs/scenes.md rendered from it in [`super::key_markdown`]).

/// One key of a scene file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SceneKey {
    /// Dotted path, as `--set` takes it (`numerics.dx`).
    pub key: &'static str,
    /// SI unit; empty for a number without one, a flag, a choice or a file name.
    pub unit: &'static str,
    /// What the key does, in a sentence or two.
    pub meaning: &'static str,
}

const fn key(key: &'static str, unit: &'static str, meaning: &'static str) -> SceneKey {
    SceneKey { key, unit, meaning }
}

/// Every key of a scene, section by section in the order of `Scene`'s fields. The defaults are not typed
/// here: [`default_text`] reads them from `Scene::default()` (and `Body::default()` for `[body]`), and a
/// test checks that the rows and the keys of a scene with every optional key set are the same set.
pub const SCENE_KEYS: &[SceneKey] = &[
    key("fluid.density", "kg/m³", "reference density ρ₀"),
    key(
        "fluid.viscosity",
        "m²/s",
        "kinematic viscosity ν (0 skips the viscous pass)",
    ),
    key("fluid.gravity", "m/s²", "magnitude of g, acting along −y"),
    key(
        "basin.width",
        "m",
        "inner width (walls at x = 0 and x = width, floor at y = 0)",
    ),
    key(
        "basin.height",
        "m",
        "wall height: walls and their particles end here",
    ),
    key(
        "basin.water_depth",
        "m",
        "depth of the still water layer over the whole width (0 for none)",
    ),
    key(
        "basin.water_blocks",
        "m",
        "extra rectangles of water at rest (a dam-break column, say), added to the layer: \
         `[{ x = [x0, x1], y = [y0, y1] }]`",
    ),
    key(
        "numerics.dx",
        "m",
        "initial particle spacing; one that does not divide `basin.width` becomes width / round(width / dx), \
         the nearest one that does (`Simulation::scene()` and summary.json report the spacing used)",
    ),
    key("numerics.h_over_dx", "", "smoothing length over spacing, h/dx"),
    key(
        "numerics.kernel",
        "",
        "kernel for density, divergence, Laplacian and viscosity sums: `quartic_spline` or `wendland_c2`",
    ),
    key(
        "numerics.pressure_gradient",
        "",
        "pressure-gradient discretisation: `corrected` (Σⱼ Vⱼ (pⱼ − pᵢ) ∇W̃ᵢⱼ with the first-order \
         correction matrix, exact for linear pressure, also at the free surface) or `symmetric` \
         (Σⱼ mⱼ (pᵢ/ρ² + pⱼ/ρ²) ∇W̃ᵢⱼ, momentum-conserving, as in Cummins & Rudman 1999)",
    ),
    key(
        "numerics.body_force",
        "",
        "the body's pressure load, for the outputs and a free body's Newton's law: `ring` (−Σ p_s n ΔΓ \
         over the outer ring of body particles, their pressure carried to the surface) or `pairwise` (the \
         reaction of the symmetric pair forces −Vᵢ V_w (pᵢ + p_w) ∇W̃ᵢw of the body particles on the fluid, \
         momentum-conserving)",
    ),
    key("numerics.cfl", "", "Courant number C in Δt ≤ C h / v"),
    key("numerics.dt_max", "s", "largest Δt"),
    key(
        "numerics.sync_interval",
        "s",
        "sub-steps of the library's `advance_to` (the FMU, `run.step_to_outputs`) land on every multiple of \
         it, so stopping (FMU communication points) on its multiples does not change the results; 0 = off. \
         `plunge run` steps freely by default and does not use it",
    ),
    key(
        "numerics.ppe_tolerance",
        "",
        "relative residual at which the pressure solve stops (against 1e-6, 1e-5 moved the Greenhow & Lin \
         penetration by 1e-7 m with 16–40 % fewer iterations; docs/benchmarks.md)",
    ),
    key(
        "numerics.preconditioner",
        "",
        "preconditioner of the pressure solve: `ilu0`, `multigrid` (smoothed aggregation, one V-cycle; \
         iterations nearly flat in dx) or `jacobi`",
    ),
    key(
        "numerics.multigrid_cell",
        "dx",
        "side of the multigrid's finest aggregation cells, in particle spacings",
    ),
    key(
        "numerics.multigrid_sweeps",
        "",
        "damped-Jacobi sweeps of the multigrid before and after each coarse correction",
    ),
    key(
        "numerics.jacobi_trial_iterations",
        "",
        "with the multigrid: Jacobi-preconditioned iterations tried before its set-up (0: none); where the \
         warm start is nearly the solution they converge and the step pays no set-up, else they are forgotten",
    ),
    key(
        "numerics.ilu_blocks",
        "",
        "vertical strips of the basin for the parallel ILU(0) preconditioner (interiors on separate threads, \
         separators numbered last; ILU(0) in another order, nothing dropped). Set by the scene, never by the \
         thread count, so results do not depend on the threads",
    ),
    key(
        "numerics.ppe_max_iterations",
        "",
        "iteration cap of the pressure solve; reaching it is an error",
    ),
    key(
        "numerics.density_invariance",
        "",
        "weight γ of the density-invariant source γ(ρ₀ − ρ)/Δt² (Shao & Lo 2003) beside the divergence \
         source, left out next to the free surface where the support is cut (`numerics.density_band`) \
         and measured next to the body as `numerics.density_near_body` says; it stops the particles' \
         volume drift, which otherwise raises the settled wall loads and feeds the water energy \
         (docs/validation.md); 0 uses the divergence alone",
    ),
    key(
        "numerics.density_near_body",
        "",
        "the density the density-invariant source measures where the body is in reach: `disc_integral` \
         (the sum over fluid and walls, the body's share of the support the kernel's integral over its disc; \
         holds the water's volume next to a moving body) or `rest` (ρ₀, the source off there; the default \
         up to 2026-12-17)",
    ),
    key(
        "numerics.density_band",
        "",
        "where next to the free surface the density-invariant source is left out (the support is cut \
         there): `surface` (within a support of a free-surface particle) or `near_surface` (within a \
         support of a particle with ∇·r below free_surface_threshold + 0.3: a row deeper below a ragged \
         surface, and the whole of a thin splash sheet; the Greenhow & Lin entry then runs through at dx 2.5 mm and Courant 0.1, where \
         `surface` throws a particle from a sheet, at the cost of a slightly larger volume drift in the drops)",
    ),
    key(
        "numerics.added_mass_refresh",
        "",
        "a free body re-solves the pressure responses to its acceleration (added mass) every this many \
         steps, reusing them in between; 1 = every step (responses a few steps old during an entry make \
         the result depend on the step count: with 4, the default up to 2026-12-18, Greenhow & Lin at dx 5 mm \
         did not converge in Δt)",
    ),
    key(
        "numerics.body_coupling",
        "",
        "a free body's acceleration: `responses` (solve at last step's, then the responses to unit \
         accelerations, Newton's law closed through the added mass) or `bordered` (two more unknowns of \
         one system with Newton's law; the responses every `added_mass_refresh` steps)",
    ),
    key(
        "numerics.response_tolerance",
        "",
        "relative residual of a body's two response solves (a free body's close Newton's law through the added \
         mass, their error entering only times the change of acceleration in a step; a prescribed body's give \
         the added mass the FMU reports, moved by at most 8e-6 of itself at 1e-1 against 1e-5)",
    ),
    key(
        "numerics.separation_test_tolerance",
        "",
        "relative residual of a free body's solve that may be followed by another for separation (it \
         tells which particles separate; tightened to `ppe_tolerance` with the same preconditioner when \
         none does)",
    ),
    key("numerics.response_force_tolerance", "", "a response solve (a free body's, or a prescribed \
         body's added-mass estimate) also stops when an iteration moves its force on the body by at most \
         this fraction of it (0: the residual alone)"),
    key(
        "numerics.artificial_viscosity",
        "",
        "α of a numerical viscosity ν_a = α h c₀, c₀ = √(g H₀) the gravity-wave speed of the initial water, \
         between fluid particles (not at walls or the body, whose friction stays physical); it damps \
         grid-scale shear modes that grew e-fold every 0.07 s at the corners of a still tank at dx = 5 mm; \
         ν_a → 0 with h. 0 = off (that still tank then goes unstable near 0.9 s)",
    ),
    key(
        "numerics.shifting",
        "",
        "particle shifting (Lind et al. 2012) after each step",
    ),
    key(
        "numerics.shifting_coefficient",
        "",
        "A in D = A h |u| Δt of the shifting (with 2, sloshing water gained 83 J in 3 s on a tank whose \
         waves hold 15 J; with 4, 17 J; docs/validation.md)",
    ),
    key(
        "numerics.shifting_max",
        "",
        "largest shift in a step, as a fraction of the distance |u| Δt the particle moves in it \
         (Δt-independent)",
    ),
    key(
        "numerics.laplacian_correction",
        "",
        "remove the Laplacian's bias for linear pressure where the support is cut (below the free surface), \
         with the last step's pressure gradient",
    ),
    key(
        "numerics.surface_pressure_offset",
        "",
        "free-surface particles carry the pressure of their depth dx/2 below the surface (along the outward \
         normal, with the last step's gradient) instead of p = 0",
    ),
    key(
        "numerics.free_surface_threshold",
        "",
        "divergence of position ∇·r below which a particle is on the free surface (p = 0); 2 inside",
    ),
    key(
        "numerics.body_separation",
        "",
        "the water may leave the body: fluid next to it whose solved pressure is below the atmosphere's, \
         and that air can reach (a chain of such particles from the free surface), gets p = 0 and the \
         pressure is solved again; off, the water never leaves the body",
    ),
    key(
        "numerics.separation_memory",
        "",
        "with body_separation: a step starts from the last step's separated water where it still \
         touches the body, and lets it return where its row says it would be pressed, instead of \
         growing the separated set afresh from the free surface every step",
    ),
    key(
        "numerics.dry_body_atmosphere",
        "",
        "ring particles of the body in air (no fluid particle within 1.5 dx of the surface point nearest \
         them) carry the atmosphere's pressure in the body's load instead of the Neumann extrapolation, \
         which continues the hydrostatic gradient into the air above the water line; the fluid's system \
         is unchanged",
    ),
    key(
        "numerics.threads",
        "",
        "worker threads (0: `RAYON_NUM_THREADS` or the CPU count)",
    ),
    key(
        "free_surface.repulsion_stiffness",
        "1/s²",
        "K of the repulsion ½K(r₀ − r)² on free-surface particles, force per unit mass per metre of \
         overlap (0: off). 2e5 stops a particle meeting another at 3 m/s within about 7 mm; Δt ≤ 0.5/√K",
    ),
    key("free_surface.repulsion_range", "dx", "r₀ in units of dx"),
    key(
        "free_surface.repulsion_damping",
        "",
        "damping ratio ζ of a dashpot on the repelled pair's normal relative velocity (1 = critical, \
         0 = bare spring, which pumps energy into sloshing water)",
    ),
    key(
        "free_surface.repulsion_pairs",
        "",
        "the pairs the repulsion acts on: `surface` (pairs with a free-surface particle, the seed's recipe; \
         a close pair whose particle becomes a surface particle releases ½K(r₀ − r)² no work stored) or \
         `all` (every pair of fluid and wall particles closer than r₀: a potential that never switches on \
         or off; pairs with a body particle act only with a surface particle, as in `surface`, so the \
         water of an impact is not pushed onto the body as a contact force)",
    ),
    key("run.t_end", "s", "end time"),
    key(
        "run.output_interval",
        "s",
        "time between rows of `timeseries.csv`",
    ),
    key(
        "run.snapshot_interval",
        "s",
        "time between VTK particle snapshots (0: the first and last only)",
    ),
    key(
        "run.picture_times",
        "s",
        "times at which PNG pictures of the particles are rendered",
    ),
    key("run.plots", "", "write PNG plots of the time series"),
    key(
        "run.frame_interval",
        "s",
        "time between frames of `animation.gif` (particles coloured by pressure, shown at 10 frames per \
         second); 0: no animation. `plunge run --no-animation` (or `--no-plots`) skips it",
    ),
    key(
        "run.reference_penetration",
        "",
        "CSV (`t_s`, `H_m`) of reference penetration for the penetration plot and metric, relative to the \
         scene file",
    ),
    key(
        "run.step_to_outputs",
        "",
        "land a sub-step on every output time (and on every `numerics.sync_interval`), as an FMU stepped at \
         the output interval does: the rows then agree with that FMU's outputs (tested to 1e-6 of the peak \
         force). By default the solver takes its own stable steps and each row is interpolated between the \
         two states around its time (up to a third fewer steps where Δt is near the output interval)",
    ),
    key(
        "probes.surge_front",
        "",
        "record the surge front (largest x of the fluid on the floor), for dam breaks",
    ),
    key(
        "probes.floor_force",
        "",
        "record the vertical force of the fluid on the floor",
    ),
    key(
        "probes.pairwise_force",
        "",
        "record the body's pressure load also as the pairwise sum of `numerics.body_force = \"pairwise\"` \
         (columns `force_pairwise_x`, `force_pairwise_y`), beside the one in use",
    ),
    key(
        "probes.energy_budget",
        "",
        "record the work each pass of the step does on the fluid (columns `work_*` of timeseries.csv: \
         gravity, viscosity, repulsion, pressure, motion, shifting, safety net, and the body's work on \
         the fluid) and the body's mechanical energy (`body_energy`)",
    ),
    key("body.radius", "m", "cylinder radius"),
    key("body.density", "kg/m³", "density of the cylinder"),
    key("body.center", "m", "centre [x, y] at t = 0"),
    key("body.velocity", "m/s", "velocity [vx, vy] at t = 0"),
    key(
        "body.angular_velocity",
        "rad/s",
        "angular velocity at t = 0, counter-clockwise",
    ),
    key(
        "body.motion",
        "",
        "`free` (Newton's second law under gravity and the fluid's force: x, y and rotation), `prescribed` \
         (position and velocity given by the library user, the FMU's inputs) or `fixed` (held where it is)",
    ),
    key(
        "body.oscillation_amplitude",
        "m",
        "for `prescribed` motion: amplitude [Ax, Ay] of a forced oscillation x(t) = centre + velocity t + \
         A sin(2π f t), set as the body's kinematics at the start of every step (as an FMU master would)",
    ),
    key(
        "body.oscillation_frequency",
        "Hz",
        "frequency f of that oscillation (0: none)",
    ),
];
