//! A pressure system to measure solvers on: the Greenhow & Lin entry (scenes/greenhow_lin_rho500.toml)
//! 5 ms after contact, the cylinder wetted and the free surface moving, at any spacing.
//!
//! Used by the criterion bench `hot_parts`, `examples/pressure_solvers.rs` and the comparison with other
//! solver crates in `peers/amg_crates/`, so that all of them measure the same matrix.

use super::assembly::{assemble, PoissonInputs, PressureSystem};
use crate::solver::block_ilu;
use crate::solver::neighbour_search::{build_neighbour_lists, CellGrid, NeighbourLists};
use crate::{Scene, Simulation};
use nalgebra::Vector2;

/// The scene the sample comes from.
const SCENE: &str = include_str!("../../../scenes/greenhow_lin_rho500.toml");

/// The system with what a preconditioner may need to know of its unknowns.
pub struct EntrySample {
    /// The simulation 5 ms into the entry (its pool runs the solves).
    pub simulation: Simulation,
    /// What the assembly read (see [`EntrySample::inputs`]).
    pub fluid_neighbours: NeighbourLists,
    pub boundary_neighbours: NeighbourLists,
    dirichlet: Vec<bool>,
    divergence: Vec<f64>,
    density: Vec<f64>,
    zero: Vec<f64>,
    gradient: Vec<Vector2<f64>>,
    pub system: PressureSystem,
    /// Right-hand side for gravity in the boundary rows and a divergence source of the size a step sees.
    pub rhs: Vec<f64>,
    /// Position of each unknown.
    pub points: Vec<Vector2<f64>>,
    /// Class of each unknown for the parallel ILU(0) (`numerics.ilu_blocks` strips).
    pub class_of_row: Vec<u32>,
    pub ilu_blocks: usize,
    pub tolerance: f64,
}

/// Advances the entry to t = 5 ms at spacing `dx` with `threads` solver threads and assembles its
/// pressure system: the free surface where ∇·r < 1.5, the divergence source 0.01·(k mod 101)/101 s⁻¹ at
/// fluid particle k (deterministic, broadband), Δt = 0.3 ms, the Laplacian corrected with the step's
/// pressure gradient, no density source.
pub fn entry_sample(dx: f64, threads: usize) -> EntrySample {
    let overrides = [
        format!("numerics.dx={dx}"),
        format!("numerics.threads={threads}"),
    ];
    let scene = Scene::from_toml_with_overrides(SCENE, &overrides).expect("the shipped scene");
    let mut simulation = Simulation::new(scene).expect("the shipped scene runs");
    simulation
        .advance_to(0.005)
        .expect("the entry's first 5 ms");
    let particles = simulation.particles();
    let positions = particles.position.clone();
    let nf = particles.fluid_count;
    let n = particles.len();
    let kernels = simulation.kernels().clone();
    let volume = dx * dx;
    let rho0 = simulation.scene().fluid.density;
    let (fluid_nl, boundary_nl) = simulation.in_pool(|| {
        let grid = CellGrid::build(&positions, kernels.search_radius());
        let fluid = build_neighbour_lists(&grid, &positions, 0..nf, |_| true, &kernels);
        let boundary = build_neighbour_lists(&grid, &positions, nf..n, |j| j < nf, &kernels);
        (fluid, boundary)
    });
    let divergence_r: Vec<f64> = (0..nf)
        .map(|i| {
            fluid_nl
                .of(i)
                .iter()
                .map(|nb| -volume * nb.r_ij.norm_squared() * nb.dw)
                .sum()
        })
        .collect();
    let dirichlet: Vec<bool> = divergence_r.iter().map(|&d| d < 1.5).collect();
    let divergence: Vec<f64> = (0..nf)
        .map(|i| 1e-2 * ((i * 7919) % 101) as f64 / 101.0)
        .collect();
    let gradient = simulation.state().pressure_gradient.clone();
    let mut sample = EntrySample {
        simulation,
        fluid_neighbours: fluid_nl,
        boundary_neighbours: boundary_nl,
        dirichlet,
        divergence,
        density: vec![rho0; nf],
        zero: vec![0.0; nf],
        gradient,
        system: PressureSystem::default(),
        rhs: Vec::new(),
        points: Vec::new(),
        class_of_row: Vec::new(),
        ilu_blocks: 0,
        tolerance: 0.0,
    };
    let system = sample.simulation.in_pool(|| assemble(&sample.inputs()));
    let simulation = &sample.simulation;
    let g = Vector2::new(0.0, -9.81);
    let rhs = system.right_hand_side(nf, rho0, true, |_| g);
    let numerics = &simulation.scene().numerics;
    let width = simulation.scene().basin.width;
    let points: Vec<Vector2<f64>> = system
        .particle_of
        .iter()
        .map(|&p| positions[p as usize])
        .collect();
    let ilu_blocks = numerics.ilu_blocks;
    let class_of_row = points
        .iter()
        .map(|p| block_ilu::class_of(p.x, width, ilu_blocks, 0.5 * kernels.search_radius()))
        .collect();
    sample.tolerance = numerics.ppe_tolerance;
    sample.rhs = rhs;
    sample.points = points;
    sample.class_of_row = class_of_row;
    sample.ilu_blocks = ilu_blocks;
    sample.system = system;
    sample
}

impl EntrySample {
    /// The assembly's inputs, as the sample assembled them.
    pub fn inputs(&self) -> PoissonInputs<'_> {
        let particles = self.simulation.particles();
        let h = self.simulation.smoothing_length();
        let dx = self.simulation.scene().numerics.dx;
        PoissonInputs {
            fluid_count: particles.fluid_count,
            particle_count: particles.len(),
            fluid_neighbours: &self.fluid_neighbours,
            boundary_neighbours: &self.boundary_neighbours,
            dirichlet: &self.dirichlet,
            divergence: &self.divergence,
            density: &self.density,
            rest_density: self.simulation.scene().fluid.density,
            volume: dx * dx,
            eta_squared: 0.01 * h * h,
            dt: 3e-4,
            density_invariance: 0.0,
            dirichlet_pressure: &self.zero,
            previous_gradient: Some(&self.gradient),
            exposed_from: particles.len(),
        }
    }
}
