use crate::kernel::KernelChoice;
pub use crate::scene::density_source::{DensityBand, DensityNearBody};
pub use crate::solver::preconditioner::PreconditionerChoice;
use serde::{Deserialize, Serialize};

/// A whole scene. Every section and key has a default, so a file states only what differs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Scene {
    pub fluid: Fluid,
    pub basin: Basin,
    pub numerics: Numerics,
    pub free_surface: FreeSurface,
    pub run: Run,
    pub probes: Probes,
    /// The rigid body; a scene without `[body]` has none and pays nothing for it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub body: Option<Body>,
}

/// The liquid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Fluid {
    /// Reference density ρ₀ in kg/m³ (default 1000).
    pub density: f64,
    /// Kinematic viscosity ν in m²/s (default 1e-6); 0 skips the viscous pass.
    pub viscosity: f64,
    /// Magnitude of gravity in m/s², acting along −y (default 9.81).
    pub gravity: f64,
}

impl Default for Fluid {
    fn default() -> Self {
        Self {
            density: 1000.0,
            viscosity: 1e-6,
            gravity: 9.81,
        }
    }
}

/// The rectangular basin: floor at y = 0, walls at x = 0 and x = width.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Basin {
    /// Inner width in m (default 1.0).
    pub width: f64,
    /// Wall height in m (default 0.9): walls and their particles end here.
    pub height: f64,
    /// Depth of the still water layer over the whole width, in m (default 0.3); 0 for none.
    pub water_depth: f64,
    /// Extra rectangles of water at rest (a dam-break column, say), added to the layer.
    pub water_blocks: Vec<WaterBlock>,
}

impl Default for Basin {
    fn default() -> Self {
        Self {
            width: 1.0,
            height: 0.9,
            water_depth: 0.3,
            water_blocks: Vec::new(),
        }
    }
}

/// An axis-aligned rectangle of water, [x0, x1] × [y0, y1] in m.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaterBlock {
    pub x: [f64; 2],
    pub y: [f64; 2],
}

/// How the pressure load on the body is measured, for the outputs and a free body's Newton's law.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum BodyForce {
    /// −Σ p_s n ΔΓ over the outer ring of body particles, the ring's pressure carried to the surface by
    /// the Neumann gradient (the surface integral ∮ −p n dΓ).
    #[default]
    Ring,
    /// The reaction of the symmetric pair forces −Vᵢ V_w (pᵢ + p_w) ∇W̃ᵢw of the body particles on the
    /// fluid particles (momentum-conserving by construction).
    Pairwise,
}

/// How a free body's Newton's law meets the pressure (docs/notes/bordered_body_system.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum BodyCoupling {
    /// Solve at last step's acceleration, then the two responses to unit accelerations, and close
    /// (m + M) a = … through the added mass M they give.
    #[default]
    Responses,
    /// The acceleration as two more unknowns of one bordered system (pressure rows and Newton's law),
    /// preconditioned with the Schur complement m + M of the stored added mass; the responses only every
    /// `added_mass_refresh` steps, for the added mass reported.
    Bordered,
}

/// How the pressure gradient in the velocity correction is discretised.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum PressureGradient {
    /// Σⱼ Vⱼ (pⱼ − pᵢ) ∇W̃ᵢⱼ with the first-order correction matrix (exact for linear pressure, also at
    /// the free surface where the support is cut).
    #[default]
    Corrected,
    /// Σⱼ mⱼ (pᵢ/ρ² + pⱼ/ρ²) ∇W̃ᵢⱼ: momentum-conserving, as in Cummins & Rudman (1999).
    Symmetric,
}

/// Discretisation and solver settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Numerics {
    /// Initial particle spacing in m (default 0.01). A spacing that does not divide `basin.width` is
    /// replaced by width / round(width / dx), the nearest one that does (`Simulation::scene()` and
    /// summary.json report the spacing used).
    pub dx: f64,
    /// Smoothing length over spacing, h/dx (default 1.3).
    pub h_over_dx: f64,
    /// Kernel for density, divergence and Laplacian sums (default `quartic_spline`).
    pub kernel: KernelChoice,
    /// Pressure-gradient discretisation (default `corrected`).
    pub pressure_gradient: PressureGradient,
    /// How the pressure load on the body is measured (default `ring`).
    pub body_force: BodyForce,
    /// Courant number C in Δt ≤ C h / v (default 0.2).
    pub cfl: f64,
    /// Upper bound on Δt in s (default 2e-3).
    pub dt_max: f64,
    /// Sub-steps never cross a multiple of this interval, s; callers that stop on its multiples (output
    /// times, an FMU's communication points) get results independent of where they stop. 0: no grid
    /// (default 1e-3).
    pub sync_interval: f64,
    /// Relative residual at which the pressure solve stops (default 1e-5: against 1e-6, the Greenhow & Lin
    /// penetration moved by 1e-7 m, the still tank's pressure error stayed at 4.9e-5 and the sloshing
    /// tank's spurious energy did not grow, with 16–40 % fewer iterations; docs/benchmarks.md).
    pub ppe_tolerance: f64,
    /// Preconditioner of the pressure solve: `multigrid`, `ilu0` or `jacobi` (default `multigrid`: on the
    /// Greenhow & Lin pressure system 6 / 7 / 7 iterations at dx 10 / 5 / 2.5 mm against ILU(0)'s
    /// 24 / 37 / 59, 1.3–1.5 µs per unknown for set-up and solve at every spacing; docs/benchmarks.md).
    pub preconditioner: PreconditionerChoice,
    /// Side of the multigrid's finest aggregation cells, in particle spacings (default 4: about 16
    /// unknowns per aggregate, the size of a particle with its kernel neighbours).
    pub multigrid_cell: f64,
    /// Damped-Jacobi sweeps of the multigrid before and after each coarse correction (default 1).
    pub multigrid_sweeps: usize,
    /// With the multigrid: Jacobi-preconditioned iterations tried before its set-up (0: none). Where
    /// the warm start is nearly the solution they converge and the step pays no set-up, which costs
    /// as much as a whole solve; a trial that does not converge is forgotten (step/pressure/solve.rs).
    pub jacobi_trial_iterations: usize,
    /// Number of vertical strips of the basin for the parallel ILU(0) of the pressure solve: the
    /// unknowns within half a kernel support of a cut between strips form its separator, numbered last,
    /// so the strips' interiors are factored and swept on separate threads (solver::block_ilu). It is
    /// ILU(0) in another order, nothing dropped: G&L at dx = 5 mm took 38.2 / 38.8 / 39.1 iterations per
    /// step with 1 / 2 / 4 strips, and 2 threads 12.7 s with one strip, 10.3 s with 2 or 4. Set by the
    /// scene, never by the thread count, so results do not depend on the threads (default 4).
    pub ilu_blocks: usize,
    /// Iteration cap of the pressure solve; reaching it is an error (default 2000).
    pub ppe_max_iterations: usize,
    /// Weight γ of the density-invariant source γ(ρ₀ − ρ)/Δt² (Shao & Lo 2003) beside the divergence
    /// source, left out next to the free surface (`density_band`) where the support is cut; 0 uses the
    /// divergence alone (default 0.02). The divergence source alone lets the particles' volume drift: after
    /// the density-500 drop at dx 10 mm the water had expanded by 4 % in 3 s and the settled wall load was
    /// 8 % above hydrostatics, and the sloshing tank gained 4.2 J/m of potential energy in 3 s the same way
    /// (the energy a driven cylinder put into the water rose by about 1 J/m per period). With γ = 0.02 (and
    /// the repulsion on all close pairs) the settled wall load of that drop is within 0.3 % and the
    /// sloshing tank's energy only falls (docs/validation.md).
    pub density_invariance: f64,
    /// The density the density-invariant source measures next to the body: `disc_integral` (the kernel
    /// sum completed by the integral over the body's disc; default) or `rest` (ρ₀, the source off there).
    pub density_near_body: DensityNearBody,
    /// Where next to the free surface the density-invariant source is left out (default `surface`).
    pub density_band: DensityBand,
    /// A free body solves the two pressure responses to its acceleration (its added mass) every this
    /// many steps and reuses them in between; 1 solves them every step (default 1: with 4, the default up
    /// to 2026-12-18, the Greenhow & Lin entry at dx = 5 mm moved +0.7 then +1.2 mm as the Courant
    /// number halved from 0.2 to 0.05, where every step's responses give +1.4 then +0.9 mm).
    pub added_mass_refresh: usize,
    /// How a free body's acceleration is found with the pressure (default `responses`).
    pub body_coupling: BodyCoupling,
    /// Relative residual at which a free body's two added-mass response solves stop (default 1e-1). They
    /// enter the pressure only multiplied by the change of the body's acceleration within a step, and
    /// Newton's law through the 2×2 added-mass matrix, where an error δM moves the acceleration by
    /// δM (a − a₀)/(m + M): at 1e-6 they took half of all iterations of a water entry, and 1e-3 moved its
    /// penetration by 1e-11 m. A relative residual is a strict measure here: a response's right-hand side
    /// lives on the body's Neumann rows only (‖b‖ ~ ρ₀ dx), the fluid rows' entries are ~10⁴ larger, so
    /// even the warm start (last step's responses) is 10²–10⁴ ‖b‖ off in that norm while its field is
    /// close. Greenhow & Lin at dx 5 mm: 1e-1 against 1e-3 moved the added mass by ≤ 4e-6 of itself and
    /// the penetration by 1.4e-8 m, with 16.8 instead of 20.7 PPE iterations per step; 3e-1 moved the
    /// added mass by 3.5 % in a step (docs/benchmarks.md). Where a separation decision falls the other
    /// way, the difference grows from there like any other: 8.2e-5 m by 0.13 s at dx 7.5 mm and Courant
    /// 0.1. The estimate a prescribed body reports (the FMU's `added_mass` output and its directional
    /// derivatives) is solved to the same tolerance: over the FMU's entry at 1 m/s (dx 10 mm, h = 1 ms)
    /// 1e-1 against 1e-5 moved it by at most 8e-6 of itself (median 1.6e-6), the force not at all.
    pub response_tolerance: f64,
    /// A response solve also stops when an iteration moves its force on the body by at most this
    /// fraction of it (0: the residual alone). The force converges long before the residual, whose norm
    /// is the fluid rows' (G&L at dx 5 mm: 1 / 2 / 3 iterations from the warm start within 5e-3 / 4e-4 /
    /// 3e-5 of the converged force, the residual still 10² / 10 / 1 ‖b‖). At 1e-3 the response iterations
    /// per step fall from 8.7 to 5.3 there, the penetration moves by ≤ 6e-6 m and the wall loads' 10 ms
    /// means by ≤ 0.12 % to 0.12 s; a prescribed body's estimate (the FMU's entry at 1 m/s) by ≤ 1.5e-3
    /// (median 2e-5), with 11 % fewer iterations in all (scripts/optimisation_log.md).
    pub response_force_tolerance: f64,
    /// Relative residual of a free body's solve that may be followed by another for separation: it
    /// decides only which particles separate, and is tightened to `ppe_tolerance` (with the same
    /// preconditioner) when none does. `ppe_tolerance` or below: every solve to `ppe_tolerance`; a
    /// prescribed body's always are (an FMU's force must not depend on its communication step).
    pub separation_test_tolerance: f64,
    /// α of a numerical viscosity ν_a = α h c₀ between fluid particles, c₀ = √(g H₀) the gravity-wave speed
    /// of the initial water, added to ν in the Morris term (not against walls or the body, whose friction
    /// stays physical). It damps grid-scale shear modes that the approximate projection leaves undamped
    /// and that grew e-fold every 0.07 s at the corners of a still tank at dx = 5 mm; ν_a → 0 with h.
    /// 0 switches it off (default 0.005: ν_a = 5.6e-5 m²/s at dx = 5 mm in the 0.3 m basin).
    pub artificial_viscosity: f64,
    /// Particle shifting (Lind et al. 2012) after each step (default true).
    pub shifting: bool,
    /// A in D = A h |u| Δt of the shifting (default 4: with 2, sloshing water gained 83 J in 3 s on a tank
    /// whose waves hold 15 J; with 4, 17 J; see docs/validation.md).
    pub shifting_coefficient: f64,
    /// Largest shift in a step as a fraction of the distance |u| Δt the particle moves in it, so the
    /// cap does not depend on Δt (default 0.5).
    pub shifting_max: f64,
    /// Remove the bias of the Laplacian for linear pressure where the support is cut (below the free
    /// surface), with the last step's pressure gradient (default true).
    pub laplacian_correction: bool,
    /// Give free-surface particles the pressure of their depth below the surface, dx/2 along the outward
    /// normal with the last step's gradient, instead of p = 0 (default true).
    pub surface_pressure_offset: bool,
    /// Divergence of position below which a particle is on the free surface (p = 0); 2 inside (default 1.5).
    pub free_surface_threshold: f64,
    /// The water may leave the body: fluid next to the body whose solved pressure is below the
    /// atmosphere's, and that air can reach (a chain of such particles from the free surface), gets p = 0
    /// and the pressure is solved again (`step::pressure::solve_pressure`). Without it the sheets that
    /// run round a cylinder's flanks stay on it and pull it down by suction that grows as dx and Δt
    /// shrink (docs/validation.md, "Separation"). Body particles whose fluid neighbours have all
    /// separated are dry: they take p = 0, not the Neumann extrapolation. Default true since
    /// 2026-12-17 (with `dry_body_atmosphere`: docs/validation.md, "The dry part of the body"); false is
    /// the seed's scheme, where the water never leaves the body.
    pub body_separation: bool,
    /// With `body_separation`: a step starts from the last step's separated water (where it still
    /// touches the body) and lets it return where its row's multiplier says it would be pressed
    /// ([`crate::step::pressure::assembly::row_pressure`] > 0), instead of growing the separated set
    /// afresh from the free surface every step. Without it the set of ~10–20 particles beside an
    /// entering cylinder gains and loses about 40 % of itself from one step to the next, and with it
    /// the added mass (G&L at dx = 5 mm, 0.02–0.05 s: last step's responses are 39 % off this step's
    /// in the median, against 1 % with separation off). With it the entry's load is 1.4–7 times
    /// smoother step to step and the solves take 12–35 % fewer iterations, but at Courant 0.05 and
    /// dx = 5 mm a splash particle is thrown to 6.8 m/s and the steps collapse, and the 750 drop's wall
    /// loads are 13.5 % apart left and right (6.5 % without): default false (docs/validation.md,
    /// "Separation with memory").
    pub separation_memory: bool,
    /// Ring particles of the body in air (no fluid particle within 1.5 dx of the surface point nearest
    /// them) carry the atmosphere's pressure in the body's load, not the Neumann extrapolation
    /// p_w = p_f + ρ₀ (g − a_w)·(x_w − x_f), which above the water line continues the hydrostatic
    /// gradient into the air: −ρ₀ g d, about −170 Pa two rows above the surface at dx = 10 mm, a
    /// suction on the dry part of a floating or entering body that grows with the body's own upward
    /// acceleration (a negative added mass). The fluid's system is unchanged. Default true since
    /// 2026-12-17 (docs/validation.md, "The dry part of the body"); false is the load before.
    pub dry_body_atmosphere: bool,
    /// Worker threads; 0 takes RAYON_NUM_THREADS or the CPU count (default 0).
    pub threads: usize,
}

impl Default for Numerics {
    fn default() -> Self {
        Self {
            dx: 0.01,
            h_over_dx: 1.3,
            kernel: KernelChoice::QuarticSpline,
            pressure_gradient: PressureGradient::Corrected,
            body_force: BodyForce::Ring,
            cfl: 0.2,
            dt_max: 2e-3,
            sync_interval: 1e-3,
            ppe_tolerance: 1e-5,
            preconditioner: PreconditionerChoice::Multigrid,
            multigrid_cell: 4.0,
            multigrid_sweeps: 1,
            jacobi_trial_iterations: 6,
            ilu_blocks: 4,
            ppe_max_iterations: 2000,
            density_invariance: 0.02,
            density_near_body: DensityNearBody::DiscIntegral,
            density_band: DensityBand::Surface,
            added_mass_refresh: 1,
            body_coupling: BodyCoupling::Responses,
            response_tolerance: 1e-1,
            response_force_tolerance: 1e-3,
            separation_test_tolerance: 1e-3,
            artificial_viscosity: 0.005,
            shifting: true,
            shifting_coefficient: 4.0,
            shifting_max: 0.5,
            laplacian_correction: true,
            surface_pressure_offset: true,
            free_surface_threshold: 1.5,
            body_separation: true,
            separation_memory: false,
            dry_body_atmosphere: true,
            threads: 0,
        }
    }
}

/// The repulsive correction on free-surface particles: potential ½K(r₀ − r)² for r < r₀.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FreeSurface {
    /// K in 1/s² (force per unit mass per metre of overlap); 0 switches it off (default 2e5: a particle
    /// meeting another at 3 m/s is stopped within about 7 mm; Δt ≤ 0.5/√K ≈ 1.1 ms).
    pub repulsion_stiffness: f64,
    /// r₀ in units of dx (default 0.8).
    pub repulsion_range: f64,
    /// Damping ratio ζ of the repulsion: a dashpot on the pair's normal relative velocity, ζ = 1 critical
    /// (default 1; 0 = the bare spring). The spring acts only on pairs with a free-surface particle, so a
    /// pair closer than r₀ releases ½K(r₀ − r)² when one of them becomes a surface particle: undamped, that
    /// pumps energy into sloshing water (measured: +50 J in 1.1 s on a 395 J tank).
    pub repulsion_damping: f64,
    /// Which pairs the repulsion acts on (default `all`; `surface` is the seed's recipe).
    pub repulsion_pairs: RepulsionPairs,
}

/// Which pairs of particles the free-surface repulsion acts on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum RepulsionPairs {
    /// Pairs with a free-surface particle (the seed's recipe). A pair closer than r₀ whose particle
    /// becomes a surface particle releases ½K(r₀ − r)² that no work stored: the spring switches on. Around
    /// a driven cylinder (scenes/driven_cylinder.toml, dx 10 mm) it did +47.7 J/m of work on the water in
    /// 10 periods against the body's +1.2 J/m, and the force turned to noise from the third period.
    Surface,
    /// Every pair of fluid and wall particles closer than r₀ (the default): a potential that never
    /// switches, so what it releases it stored. In a healthy lattice no pair is that close, so it acts only
    /// where particles cluster; the same driven cylinder's repulsion work stays within ±0.03 J/m. Pairs
    /// with a body particle keep the seed's rule (only with a surface particle): on every close pair the
    /// repulsion pressed the water of a forced entry against the body as a contact force (3 m/s, dx 18 mm:
    /// slamming coefficient 1.77× Campbell & Weynberg's at s/D = 0.3, against 1.04× with this rule).
    #[default]
    All,
}

impl Default for FreeSurface {
    fn default() -> Self {
        Self {
            repulsion_stiffness: 2.0e5,
            repulsion_range: 0.8,
            repulsion_damping: 1.0,
            repulsion_pairs: RepulsionPairs::All,
        }
    }
}

/// What to run and write.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Run {
    /// End time in s (default 1.0).
    pub t_end: f64,
    /// Time between rows of `timeseries.csv`, s (default 0.005).
    pub output_interval: f64,
    /// Time between VTK particle snapshots, s; 0 writes none but the first and last (default 0.1).
    pub snapshot_interval: f64,
    /// Times (s) at which PNG pictures of the particles are rendered (default none).
    pub picture_times: Vec<f64>,
    /// Write PNG plots of the time series (default true).
    pub plots: bool,
    /// Time between frames of `plunge run`'s `animation.gif`, s; 0 writes no animation (default 0.02:
    /// shown at 10 frames per second, 5 times slower than the flow).
    pub frame_interval: f64,
    /// Reference data file (CSV) for the penetration plot and metric, relative to the scene file.
    pub reference_penetration: Option<String>,
    /// `plunge run` lands a sub-step on every output time (and on every `numerics.sync_interval`), as an
    /// FMU stepped at the output interval does, and its rows then agree with that FMU's outputs (to 1e-6
    /// of the peak force in the test). By default (false) the solver takes its own stable steps and each
    /// row is interpolated between the two states around its time: up to a third fewer steps where Δt is
    /// near the output interval.
    pub step_to_outputs: bool,
}

impl Default for Run {
    fn default() -> Self {
        Self {
            t_end: 1.0,
            output_interval: 0.005,
            snapshot_interval: 0.1,
            picture_times: Vec::new(),
            plots: true,
            frame_interval: 0.02,
            reference_penetration: None,
            step_to_outputs: false,
        }
    }
}

/// Optional measurements; each costs only when asked for.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Probes {
    /// Record the surge front (largest x of the fluid on the floor), for dam breaks.
    pub surge_front: bool,
    /// Record the vertical force of the fluid on the floor.
    pub floor_force: bool,
    /// Record the work each pass of the step does on the fluid (`step::energy_budget`; columns
    /// `work_*` of timeseries.csv), and the body's mechanical energy.
    pub energy_budget: bool,
    /// Record the body's pressure load also as the pairwise sum (`numerics.body_force = "pairwise"`)
    /// beside the one in use (columns `force_pairwise_x`, `force_pairwise_y`).
    pub pairwise_force: bool,
}

/// How the body moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum BodyMotion {
    /// Newton's second law under gravity and the hydrodynamic force (x, y and rotation).
    #[default]
    Free,
    /// Position and velocity given by the library user (the FMU's inputs).
    Prescribed,
    /// Held where it is.
    Fixed,
}

/// A rigid circular cylinder, per metre of span.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Body {
    /// Radius in m (default 0.055).
    pub radius: f64,
    /// Density in kg/m³ (default 500).
    pub density: f64,
    /// Centre [x, y] at t = 0, m (default [0.5, 0.855]).
    pub center: [f64; 2],
    /// Velocity [vx, vy] at t = 0, m/s (default at rest).
    pub velocity: [f64; 2],
    /// Angular velocity at t = 0, rad/s, counter-clockwise (default 0).
    pub angular_velocity: f64,
    /// `free`, `prescribed` or `fixed` (default `free`).
    pub motion: BodyMotion,
    /// For `prescribed` motion: amplitude [Ax, Ay] of a forced oscillation about the straight path,
    /// x(t) = center + velocity t + A sin(2π f t), m (default [0, 0]).
    pub oscillation_amplitude: [f64; 2],
    /// Frequency f of the forced oscillation, Hz (default 0: none).
    pub oscillation_frequency: f64,
}

impl Body {
    /// The forced oscillation's kinematics at time t: (x, v, a), or `None` when the body has none.
    pub fn oscillation_at(&self, t: f64) -> Option<[[f64; 2]; 3]> {
        let amplitude = self.oscillation_amplitude;
        let f = self.oscillation_frequency;
        if self.motion != BodyMotion::Prescribed || f <= 0.0 || amplitude == [0.0, 0.0] {
            return None;
        }
        let omega = 2.0 * std::f64::consts::PI * f;
        let (s, c) = (omega * t).sin_cos();
        let axis = |k: usize| {
            [
                self.center[k] + self.velocity[k] * t + amplitude[k] * s,
                self.velocity[k] + amplitude[k] * omega * c,
                -amplitude[k] * omega * omega * s,
            ]
        };
        let (x, y) = (axis(0), axis(1));
        Some([[x[0], y[0]], [x[1], y[1]], [x[2], y[2]]])
    }
}

impl Default for Body {
    fn default() -> Self {
        Self {
            radius: 0.055,
            density: 500.0,
            center: [0.5, 0.855],
            velocity: [0.0, 0.0],
            angular_velocity: 0.0,
            motion: BodyMotion::Free,
            oscillation_amplitude: [0.0, 0.0],
            oscillation_frequency: 0.0,
        }
    }
}
