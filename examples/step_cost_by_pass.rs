//! The cost of one step split by pass (src/step/), for the table in docs/benchmarks.md.
//!
//! `cargo run --release --example step_cost_by_pass -- [--dx 0.005] [--steps 40] [--threads 2]
//! [--only TEXT] [--start T] [--order cell|shuffled] [--set KEY=VALUE ...]`
//!
//! `--only` keeps the cases whose name contains TEXT; `--set` (repeatable) adds a scene setting to every
//! case, to compare a default against its option. `--start` replaces every case's start time.
//! `--order` renumbers the fluid particles of the state at the start time (every per-particle field
//! of the state permuted alike, so the same flow): `cell` in the order of cells of the search radius
//! (row by row), `shuffled` at random (a fixed seed): how much the step's cost depends on the particles'
//! order in memory.
//!
//! For each case: advance to its start time with the solver's own stable steps (not measured), clear
//! the pass timings, take `--steps` more steps and print the mean wall time per step of every pass, "—"
//! for a pass the scene never ran. The reference drop is measured after the cylinder entered the water
//! (t = 0.40 s; contact at 0.32 s). The FMU case steps as the FMU does for a master at h = 1 ms: the
//! cylinder prescribed (held above still water), `advance_to` each millisecond, the added mass estimated
//! at each communication step's end; its figures are per solver step.
use plunge::step::Pass;
use plunge::{Scene, Simulation, SimulationState};
use std::time::Instant;

struct Case {
    name: &'static str,
    scene: &'static str,
    overrides: &'static [&'static str],
    start: f64,
    /// Stepped as the FMU steps (communication steps of this length, the added mass estimated).
    communication_step: Option<f64>,
}

const CASES: &[Case] = &[
    Case {
        name: "still tank",
        scene: "scenes/still_tank.toml",
        overrides: &[],
        start: 0.0,
        communication_step: None,
    },
    Case {
        name: "still tank, ν = 0, no repulsion, no shifting",
        scene: "scenes/still_tank.toml",
        overrides: &[
            "fluid.viscosity=0",
            "numerics.artificial_viscosity=0",
            "free_surface.repulsion_stiffness=0",
            "numerics.shifting=false",
        ],
        start: 0.0,
        communication_step: None,
    },
    Case {
        name: "sloshing tank",
        scene: "scenes/sloshing.toml",
        overrides: &[],
        start: 0.2,
        communication_step: None,
    },
    Case {
        name: "buoyancy (fixed cylinder)",
        scene: "scenes/buoyancy.toml",
        overrides: &[],
        start: 0.0,
        communication_step: None,
    },
    Case {
        name: "reference drop (ρ 500), in the water",
        scene: "scenes/seed_rho500.toml",
        overrides: &[],
        start: 0.40,
        communication_step: None,
    },
    Case {
        name: "FMU, cylinder held above still water, h = 1 ms",
        scene: "scenes/seed_rho500.toml",
        overrides: &["body.motion=\"prescribed\""],
        start: 0.0,
        communication_step: Some(0.001),
    },
];

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let value = |flag: &str, default: &str| {
        args.iter()
            .position(|a| a == flag)
            .and_then(|i| args.get(i + 1).cloned())
            .unwrap_or_else(|| default.to_string())
    };
    let dx = value("--dx", "0.005");
    let steps: usize = value("--steps", "40").parse().expect("--steps N");
    let threads = value("--threads", "2");
    let only = value("--only", "");
    let start: Option<f64> = args
        .iter()
        .position(|a| a == "--start")
        .map(|_| value("--start", "").parse().expect("--start T"));
    let order = value("--order", "");
    let sets: Vec<String> = args
        .windows(2)
        .filter(|w| w[0] == "--set")
        .map(|w| w[1].clone())
        .collect();
    let mut rows = Vec::new();
    for case in CASES.iter().filter(|c| c.name.contains(only.as_str())) {
        let text = std::fs::read_to_string(case.scene).expect("run from the repository root");
        let mut overrides: Vec<String> = case.overrides.iter().map(|s| s.to_string()).collect();
        overrides.push(format!("numerics.dx={dx}"));
        overrides.push(format!("numerics.threads={threads}"));
        overrides.extend(sets.iter().cloned());
        let scene = Scene::from_toml_with_overrides(&text, &overrides).expect("scene");
        let mut sim = Simulation::new(scene).expect("simulation");
        let case_start = start.unwrap_or(case.start);
        while sim.time() < case_start {
            let dt = sim.stable_dt().min(case_start - sim.time()).max(1e-9);
            sim.advance_by(dt).expect("step");
        }
        if !order.is_empty() {
            let radius = 2.5 * sim.smoothing_length();
            let state = renumbered(sim.state(), &order, radius);
            sim.set_state(state).expect("same layout");
        }
        sim.clear_pass_timings();
        let wall = Instant::now();
        let first = sim.state().steps;
        if let Some(h) = case.communication_step {
            sim.set_added_mass_estimation(true);
            let mut k = 0;
            while sim.state().steps - first < steps as u64 {
                k += 1;
                sim.advance_to(case_start + k as f64 * h).expect("step");
            }
        } else {
            for _ in 0..steps {
                let dt = sim.stable_dt();
                sim.advance_by(dt).expect("step");
            }
        }
        let steps = (sim.state().steps - first) as usize;
        let total = wall.elapsed().as_secs_f64() / steps as f64;
        eprintln!("{}: {:.2} ms per step", case.name, total * 1e3);
        rows.push((
            case.name,
            sim.particles().len(),
            total,
            sim.pass_timings().clone(),
            steps,
        ));
    }
    print!("| pass |");
    for (name, particles, _, _, _) in &rows {
        print!(" {name} ({particles} particles) |");
    }
    print!("\n|---|");
    for _ in &rows {
        print!("---:|");
    }
    println!();
    for pass in Pass::ALL {
        print!("| {} |", pass.name());
        for (_, _, _, timings, steps) in &rows {
            if timings.runs(pass) == 0 {
                print!(" — |");
            } else {
                let ms = timings.total(pass).as_secs_f64() * 1e3 / *steps as f64;
                print!(" {ms:.3} |");
            }
        }
        println!();
    }
    print!("| **whole step** (with the time-step limit) |");
    for (_, _, total, _, _) in &rows {
        print!(" **{:.3}** |", total * 1e3);
    }
    println!();
}

/// The state with its fluid particles renumbered: `order[new] = old`.
fn renumbered(state: &SimulationState, how: &str, radius: f64) -> SimulationState {
    let nf = state.particles.fluid_count;
    let x = &state.particles.position;
    let mut order: Vec<usize> = (0..nf).collect();
    match how {
        "cell" => {
            let key = |i: usize| {
                let (cx, cy) = (
                    (x[i].x / radius).floor() as i64,
                    (x[i].y / radius).floor() as i64,
                );
                (cy, cx, i)
            };
            order.sort_by_key(|&i| key(i));
        }
        "shuffled" => {
            // A fixed linear congruential sequence: the same shuffle every run.
            let mut seed: u64 = 0x2545_f491_4f6c_dd1d;
            for k in (1..nf).rev() {
                seed = seed
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                order.swap(k, (seed >> 33) as usize % (k + 1));
            }
        }
        other => panic!("--order cell|shuffled, got {other}"),
    }
    let mut out = state.clone();
    fn permute<T: Copy>(order: &[usize], v: &mut [T], from: &[T]) {
        for (new, &old) in order.iter().enumerate() {
            v[new] = from[old];
        }
    }
    let p = &state.particles;
    permute(&order, &mut out.particles.position, &p.position);
    permute(&order, &mut out.particles.velocity, &p.velocity);
    permute(&order, &mut out.particles.pressure, &p.pressure);
    permute(&order, &mut out.particles.kind, &p.kind);
    permute(&order, &mut out.particles.layer, &p.layer);
    permute(&order, &mut out.particles.normal, &p.normal);
    permute(&order, &mut out.particles.wall_side, &p.wall_side);
    permute(&order, &mut out.free_surface, &state.free_surface);
    permute(&order, &mut out.pressure_gradient, &state.pressure_gradient);
    if !state.response_x.is_empty() {
        permute(&order, &mut out.response_x, &state.response_x);
        permute(&order, &mut out.response_y, &state.response_y);
    }
    if !state.separated.is_empty() {
        permute(&order, &mut out.separated, &state.separated);
    }
    out
}
