//! Criterion benchmarks of the hot parts of a step, on the reference basin at dx = 5 mm (1 m × 0.3 m of
//! water, about 12 000 fluid particles, the cylinder at first contact moving down at 2.955 m/s):
//! neighbour search, pressure Poisson assembly, pressure solve (ILU(0)-BiCGSTAB to 1e-6, cold start),
//! and one whole step of the free-body case.
//!
//!     cargo bench --bench hot_parts
//!
//! Wall time on shared machines is noisy: compare versions of a kernel by instruction counts
//! (`valgrind --tool=callgrind`), see docs/benchmarks.md.
use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use plunge::solver::bicgstab;
use plunge::solver::neighbour_search::{build_neighbour_lists, CellGrid};
use plunge::solver::preconditioner::Preconditioner;
use plunge::solver::preconditioner::PreconditionerChoice;
use plunge::step::pressure::assembly::{assemble, PoissonInputs};
use plunge::{Scene, Simulation};
use std::hint::black_box;

fn reference_at_contact() -> Simulation {
    let text = include_str!("../scenes/greenhow_lin_rho500.toml");
    let overrides = [
        "numerics.dx=0.005".to_string(),
        "numerics.threads=1".to_string(),
    ];
    let scene = Scene::from_toml_with_overrides(text, &overrides).expect("scene");
    let mut sim = Simulation::new(scene).expect("simulation");
    // A few milliseconds into the entry: a wetted body, a moving free surface.
    sim.advance_to(0.005).expect("advance");
    sim
}

fn hot_parts(c: &mut Criterion) {
    let sim = reference_at_contact();
    let particles = sim.particles();
    let positions = particles.position.clone();
    let nf = particles.fluid_count;
    let n = particles.len();
    let kernels = sim.kernels().clone();
    let dx = sim.scene().numerics.dx;
    let volume = dx * dx;
    let rho0 = sim.scene().fluid.density;
    let h = sim.smoothing_length();

    let search = |positions: &[nalgebra::Vector2<f64>]| {
        let grid = CellGrid::build(positions, kernels.search_radius());
        let fluid = build_neighbour_lists(&grid, positions, 0..nf, |_| true, &kernels);
        let boundary = build_neighbour_lists(&grid, positions, nf..n, |j| j < nf, &kernels);
        (fluid, boundary)
    };
    c.bench_function("neighbour search (dx 5 mm)", |b| {
        b.iter(|| black_box(sim.in_pool(|| search(&positions))))
    });

    let (fluid_nl, boundary_nl) = sim.in_pool(|| search(&positions));
    // Free surface by ∇·r < 1.5, as the step decides it; a divergence source of the size a step sees.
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
    c.bench_function("PPE assembly (dx 5 mm)", |b| {
        b.iter(|| black_box(sim.in_pool(|| assemble(&inputs))))
    });

    let system = sim.in_pool(|| assemble(&inputs));
    let g = nalgebra::Vector2::new(0.0, -9.81);
    let rhs = system.right_hand_side(nf, rho0, true, |_| g);
    eprintln!(
        "PPE system: {} unknowns, {} non-zeros",
        system.rhs.len(),
        system.matrix.non_zeros()
    );
    c.bench_function("PPE solve, ILU(0)-BiCGSTAB to 1e-6, cold (dx 5 mm)", |b| {
        b.iter_batched(
            || vec![0.0; rhs.len()],
            |mut x| {
                sim.in_pool(|| {
                    let preconditioner =
                        Preconditioner::new(PreconditionerChoice::Ilu0, &system.matrix);
                    let report =
                        bicgstab::solve(&system.matrix, &preconditioner, &rhs, &mut x, 1e-6, 2000);
                    assert!(report.converged);
                    black_box(report.iterations)
                })
            },
            BatchSize::LargeInput,
        )
    });

    let state = sim.state().clone();
    let mut stepping = reference_at_contact();
    let mut group = c.benchmark_group("step");
    group.sample_size(10);
    group.bench_function("one step, free body at entry (dx 5 mm)", |b| {
        b.iter_batched(
            || state.clone(),
            |s| {
                stepping.set_state(s).expect("state");
                stepping.step(3e-4).expect("step");
            },
            BatchSize::LargeInput,
        )
    });
    group.finish();
}

criterion_group!(benches, hot_parts);
criterion_main!(benches);
