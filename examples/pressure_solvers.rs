//! The pressure solve's preconditioners side by side on the pressure system of the Greenhow & Lin entry
//! (5 ms after contact) at several spacings: set-up time, BiCGSTAB iterations and solve time from a
//! cold start to the default tolerance, and the multigrid's levels.
//!
//!     cargo run --release --example pressure_solvers -- [dx ...] [--threads N] [--cell C] [--sweeps S]
//!
//! Prints one Markdown table (docs/benchmarks.md, "Pressure solve against resolution"). With
//! `PLUNGE_DUMP_SYSTEM=DIR` it also writes each system to DIR (Matrix Market and the right-hand side).
use plunge::fixtures::entry_sample::entry_sample;
use plunge::solver::bicgstab;
use plunge::solver::multigrid::MultigridSettings;
use plunge::solver::preconditioner::{Preconditioner, PreconditionerChoice, PreconditionerLayout};
use plunge::step::pressure::solve::multigrid_settings;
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
    let sample = entry_sample(dx, threads);
    let system = &sample.system;
    let layout = PreconditionerLayout {
        class_of_row: &sample.class_of_row,
        strips: sample.ilu_blocks,
        points: &sample.points,
        multigrid: MultigridSettings {
            first_cell: cell * dx,
            sweeps,
            ..multigrid_settings(&sample.simulation.scene().numerics)
        },
    };
    for choice in [PreconditionerChoice::Ilu0, PreconditionerChoice::Multigrid] {
        let (mut setup, mut solve) = (f64::INFINITY, f64::INFINITY);
        let mut iterations = 0;
        let mut levels = String::from("—");
        let mut complexity = String::from("—");
        for _ in 0..REPEATS {
            sample.simulation.in_pool(|| {
                let started = Instant::now();
                let preconditioner = Preconditioner::build(choice, &system.matrix, &layout);
                let built = Instant::now();
                let mut x = vec![0.0; sample.rhs.len()];
                let report = bicgstab::solve(
                    &system.matrix,
                    &preconditioner,
                    &sample.rhs,
                    &mut x,
                    sample.tolerance,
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
    if let Some(folder) = std::env::var_os("PLUNGE_DUMP_SYSTEM") {
        dump(&sample, std::path::Path::new(&folder), dx);
    }
}

/// Writes the matrix (Matrix Market, coordinate real general, 1-based) and the right-hand side (one value
/// per line) for solvers outside this crate (peers/amg_crates/).
fn dump(sample: &plunge::fixtures::entry_sample::EntrySample, folder: &std::path::Path, dx: f64) {
    use std::fmt::Write as _;
    let m = &sample.system.matrix;
    let mut text = String::from("%%MatrixMarket matrix coordinate real general\n");
    writeln!(text, "{} {} {}", m.rows(), m.rows(), m.non_zeros()).unwrap();
    for i in 0..m.rows() {
        for k in m.row_start[i]..m.row_start[i + 1] {
            writeln!(text, "{} {} {:e}", i + 1, m.column[k] + 1, m.value[k]).unwrap();
        }
    }
    std::fs::create_dir_all(folder).expect("dump folder");
    let stem = format!("pressure_dx{}mm", dx * 1e3);
    std::fs::write(folder.join(format!("{stem}.mtx")), text).expect("write the matrix");
    let rhs: String = sample.rhs.iter().map(|v| format!("{v:e}\n")).collect();
    std::fs::write(folder.join(format!("{stem}_rhs.txt")), rhs).expect("write the right-hand side");
}
