//! Criterion benchmarks of the hot parts of a step, on the reference basin at dx = 5 mm (1 m × 0.3 m of
//! water, about 12 000 fluid particles, the cylinder at first contact moving down at 2.955 m/s):
//! neighbour search, pressure Poisson assembly, pressure solve (ILU(0)- and multigrid-BiCGSTAB to 1e-6,
//! cold start),
//! and one whole step of the free-body case.
//!
//!     cargo bench --bench hot_parts
//!
//! Wall time on shared machines is noisy: compare versions of a kernel by instruction counts
//! (`valgrind --tool=callgrind`), see docs/benchmarks.md.
use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use plunge::fixtures::entry_sample::entry_sample;
use plunge::solver::bicgstab;
use plunge::solver::neighbour_search::{build_neighbour_lists, CellGrid};
use plunge::solver::preconditioner::{Preconditioner, PreconditionerChoice, PreconditionerLayout};
use plunge::step::pressure::assembly::assemble;
use plunge::step::pressure::solve::multigrid_settings;
use std::hint::black_box;

fn hot_parts(c: &mut Criterion) {
    // A few milliseconds into the entry: a wetted body, a moving free surface.
    let sample = entry_sample(0.005, 1);
    let sim = &sample.simulation;
    let particles = sim.particles();
    let positions = particles.position.clone();
    let nf = particles.fluid_count;
    let n = particles.len();
    let kernels = sim.kernels().clone();

    let search = |positions: &[nalgebra::Vector2<f64>]| {
        let grid = CellGrid::build(positions, kernels.search_radius());
        let fluid = build_neighbour_lists(&grid, positions, 0..nf, |_| true, &kernels);
        let boundary = build_neighbour_lists(&grid, positions, nf..n, |j| j < nf, &kernels);
        (fluid, boundary)
    };
    c.bench_function("neighbour search (dx 5 mm)", |b| {
        b.iter(|| black_box(sim.in_pool(|| search(&positions))))
    });

    let inputs = sample.inputs();
    c.bench_function("PPE assembly (dx 5 mm)", |b| {
        b.iter(|| black_box(sim.in_pool(|| assemble(&inputs))))
    });

    let system = &sample.system;
    let rhs = &sample.rhs;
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
                        bicgstab::solve(&system.matrix, &preconditioner, rhs, &mut x, 1e-6, 2000);
                    assert!(report.converged);
                    black_box(report.iterations)
                })
            },
            BatchSize::LargeInput,
        )
    });

    let layout = PreconditionerLayout {
        class_of_row: &sample.class_of_row,
        strips: sample.ilu_blocks,
        points: &sample.points,
        multigrid: multigrid_settings(&sim.scene().numerics),
    };
    c.bench_function(
        "PPE solve, multigrid-BiCGSTAB to 1e-6, cold (dx 5 mm)",
        |b| {
            b.iter_batched(
                || vec![0.0; rhs.len()],
                |mut x| {
                    sim.in_pool(|| {
                        let preconditioner = Preconditioner::build(
                            PreconditionerChoice::Multigrid,
                            &system.matrix,
                            &layout,
                        );
                        let report = bicgstab::solve(
                            &system.matrix,
                            &preconditioner,
                            rhs,
                            &mut x,
                            1e-6,
                            2000,
                        );
                        assert!(report.converged);
                        black_box(report.iterations)
                    })
                },
                BatchSize::LargeInput,
            )
        },
    );

    let state = sim.state().clone();
    let mut stepping = entry_sample(0.005, 1).simulation;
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
