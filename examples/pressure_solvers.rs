//! The pressure solve's preconditioners side by side on the pressure system of the Greenhow & Lin entry
//! (5 ms after contact) at several spacings: set-up time, BiCGSTAB iterations and solve time from a
//! cold start to the default tolerance, and the multigrid's levels.
//!
//!     cargo run --release --example pressure_solvers -- [dx ...] [--threads N] [--cell C] [--sweeps S]
//!
//! Prints one Markdown table (docs/benchmarks.md, "Pressure solve against resolution").
use nalgebra::Vector2;
use plunge::solver::bicgstab;
use plunge::solver::block_ilu;
use plunge::solver::multigrid::MultigridSettings;
use plunge::solver::neighbour_search::{build_neighbour_lists, CellGrid};
use plunge::solver::preconditioner::{Preconditioner, PreconditionerChoice, PreconditionerLayout};
use plunge::step::pressure::assembly::{assemble, PoissonInputs};
use plunge::{Scene, Simulation};
use std::time::Instant;

/// Repetitions of each timing; the fastest is reported (a shared machine only ever adds time).
const REPEATS: usize = 3;

fn main() {
    let mut spacings = Vec::new();
    let mut threads = 2usize;
    let mut cell = 4.0;
    let mut sweeps = 1usize;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |name: &str| -> String {
            args.next()
                .unwrap_or_else(|| panic!("{name} needs a value"))
        };
        match a.as_str() {
            "--threads" => threads = value("--threads").parse().expect("--threads N"),
            "--cell" => cell = value("--cell").parse().expect("--cell C"),
            "--sweeps" => sweeps = value("--sweeps").parse().expect("--sweeps S"),
            dx => spacings.push(dx.parse::<f64>().expect("a spacing in m")),
        }
    }
    if spacings.is_empty() {
        spacings = vec![0.01, 0.005, 0.0025];
    }
    println!(
        "dx (mm) | unknowns | non-zeros | preconditioner | set-up (ms) | iterations | solve (ms) | total (ms) | levels (unknowns) | operator complexity"
    );
    println!("--- | --- | --- | --- | --- | --- | --- | --- | --- | ---");
    for dx in spacings {
        compare_at(dx, threads, cell, sweeps);
    }
}

fn compare_at(dx: f64, threads: usize, cell: f64, sweeps: usize) {
    let text = include_str!("../scenes/greenhow_lin_rho500.toml");
    let overrides = [
        format!("numerics.dx={dx}"),
        format!("numerics.threads={threads}"),
    ];
    let scene = Scene::from_toml_with_overrides(text, &overrides).expect("scene");
    let mut sim = Simulation::new(scene).expect("simulation");
    // The body touches the water at t = 0: 5 ms in, it is wetted and the surface moves.
    sim.advance_to(0.005).expect("advance");
    let particles = sim.particles();
    let positions = particles.position.clone();
    let nf = particles.fluid_count;
    let n = particles.len();
    let kernels = sim.kernels().clone();
    let volume = dx * dx;
    let rho0 = sim.scene().fluid.density;
    let h = sim.smoothing_length();
    let (fluid_nl, boundary_nl) = sim.in_pool(|| {
        let grid = CellGrid::build(&positions, kernels.search_radius());
        let fluid = build_neighbour_lists(&grid, &positions, 0..nf, |_| true, &kernels);
        let boundary = build_neighbour_lists(&grid, &positions, nf..n, |j| j < nf, &kernels);
        (fluid, boundary)
    });
    // The free surface as the step finds it (∇·r < 1.5), the divergence a step sees there.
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
    let density = vec![rho0; nf];
    let zero = vec![0.0; nf];
    let gradient = sim.state().pressure_gradient.clone();
    let inputs = PoissonInputs {
        fluid_count: nf,
        particle_count: n,
        fluid_neighbours: &fluid_nl,
        boundary_neighbours: &boundary_nl,
        dirichlet: &dirichlet,
        divergence: &divergence,
        density: &density,
        rest_density: rho0,
        volume,
        eta_squared: 0.01 * h * h,
        dt: 3e-4,
        density_invariance: 0.0,
        dirichlet_pressure: &zero,
        previous_gradient: Some(&gradient),
    };
    let system = sim.in_pool(|| assemble(&inputs));
    let g = Vector2::new(0.0, -9.81);
    let rhs = system.right_hand_side(nf, rho0, true, |_| g);
    let numerics = &sim.scene().numerics;
    let width = sim.scene().basin.width;
    let points: Vec<Vector2<f64>> = system
        .particle_of
        .iter()
        .map(|&p| positions[p as usize])
        .collect();
    let class_of_row: Vec<u32> = points
        .iter()
        .map(|p| {
            block_ilu::class_of(
                p.x,
                width,
                numerics.ilu_blocks,
                0.5 * kernels.search_radius(),
            )
        })
        .collect();
    let layout = PreconditionerLayout {
        class_of_row: &class_of_row,
        strips: numerics.ilu_blocks,
        points: &points,
        multigrid: MultigridSettings {
            first_cell: cell * dx,
            coarsening: 3.0,
            coarsest_size: 150,
            sweeps,
        },
    };
    let tolerance = numerics.ppe_tolerance;
    for choice in [PreconditionerChoice::Ilu0, PreconditionerChoice::Multigrid] {
        let (mut setup, mut solve) = (f64::INFINITY, f64::INFINITY);
        let mut iterations = 0;
        let mut levels = String::from("—");
        let mut complexity = String::from("—");
        for _ in 0..REPEATS {
            sim.in_pool(|| {
                let started = Instant::now();
                let preconditioner = Preconditioner::build(choice, &system.matrix, &layout);
                let built = Instant::now();
                let mut x = vec![0.0; rhs.len()];
                let report = bicgstab::solve(
                    &system.matrix,
                    &preconditioner,
                    &rhs,
                    &mut x,
                    tolerance,
                    2000,
                );
                assert!(report.converged, "{choice:?} did not converge");
                setup = setup.min((built - started).as_secs_f64() * 1e3);
                solve = solve.min(built.elapsed().as_secs_f64() * 1e3);
                iterations = report.iterations;
                if let Preconditioner::Multigrid(mg) = &preconditioner {
                    levels = format!("{:?}", mg.level_sizes(&system.matrix));
                    complexity = format!("{:.2}", mg.operator_complexity(&system.matrix));
                }
            });
        }
        println!(
            "{} | {} | {} | {:?} | {:.1} | {} | {:.1} | {:.1} | {} | {}",
            dx * 1e3,
            system.rhs.len(),
            system.matrix.non_zeros(),
            choice,
            setup,
            iterations,
            solve,
            setup + solve,
            levels,
            complexity
        );
    }
}
