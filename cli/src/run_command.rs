//! `plunge run`: reads the scene, runs it and writes its outputs.

use crate::animation::Animation;
use crate::reference_data;
use crate::reference_metrics::add_reference_metrics;
use crate::run_loop::{output_times, step_through_outputs, SnapshotsAndPictures};
use crate::run_plots::draw_plots;
use crate::summary::Summary;
use crate::timeseries::TimeSeries;
use crate::vtk_writer;
use indicatif::{ProgressBar, ProgressStyle};
use plunge::{Scene, Simulation, DEFAULT_SCENE};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// Scene file (TOML); the embedded default (the reference cylinder drop) when left out.
    pub scene: Option<PathBuf>,
    /// Output folder.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Override a scene key: --set numerics.dx=0.01 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub overrides: Vec<String>,
    /// Write no PNG plots or pictures.
    #[arg(long)]
    pub no_plots: bool,
    /// Write no VTK snapshots.
    #[arg(long)]
    pub no_snapshots: bool,
    /// Extra times (s) at which to render particle pictures, comma-separated.
    #[arg(long, value_delimiter = ',')]
    pub picture_times: Vec<f64>,
    /// Write no animation.gif (also skipped by --no-plots or `run.frame_interval = 0`).
    #[arg(long)]
    pub no_animation: bool,
}

/// Reads a scene file (or the default) with overrides; the message names the file and the key.
pub fn load_scene(path: Option<&Path>, overrides: &[String]) -> Result<Scene, String> {
    let (name, text) = match path {
        Some(p) => (
            p.display().to_string(),
            std::fs::read_to_string(p).map_err(|e| format!("cannot read {}: {e}", p.display()))?,
        ),
        None => ("the default scene".to_string(), DEFAULT_SCENE.to_string()),
    };
    Scene::from_toml_with_overrides(&text, overrides).map_err(|e| format!("{name}: {e}"))
}

/// What `plunge run` knows before it builds the simulation: the scene, its reference data and which
/// outputs to write.
struct RunSetup {
    scene: Scene,
    /// The scene file as given, or `default`, for summary.json.
    scene_name: String,
    /// The measured penetration of `run.reference_penetration`, (t, H) pairs.
    reference: Option<Vec<(f64, f64)>>,
    /// PNG plots and pictures (the scene's `run.plots` unless `--no-plots`).
    plots: bool,
    /// VTK snapshots (unless `--no-snapshots`).
    snapshots: bool,
    /// animation.gif: with plots, unless `--no-animation` or `run.frame_interval = 0`.
    animation: bool,
    /// The scene's picture times and those of `--picture-times`, sorted.
    picture_times: Vec<f64>,
}

/// The animation's file name in the output folder.
const ANIMATION: &str = "animation.gif";

/// Exit code 2: the scene, its reference data or the output folder could not be used (nothing ran).
const SETUP_FAILED: u8 = 2;

/// Runs a scene: exit code 0 when every output was written, 1 when the run stopped early or an output
/// failed, 2 when the run could not start.
pub fn run(args: RunArgs) -> ExitCode {
    let setup = match read_scene_and_prepare_output_folder(&args) {
        Ok(setup) => setup,
        Err(message) => {
            eprintln!("error: {message}");
            return ExitCode::from(SETUP_FAILED);
        }
    };
    let scene = &setup.scene;
    // The wall time includes building the particles and the boundary.
    let started = Instant::now();
    let mut sim = match Simulation::new(scene.clone()) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(SETUP_FAILED);
        }
    };
    let snapshot_dir = args.out.join("snapshots");
    if setup.snapshots {
        if let Err(e) = std::fs::create_dir_all(&snapshot_dir) {
            eprintln!("error: cannot create {}: {e}", snapshot_dir.display());
            return ExitCode::from(SETUP_FAILED);
        }
    }
    // Pictures are PNGs too: none without plots.
    let picture_times: &[f64] = if setup.plots {
        &setup.picture_times
    } else {
        &[]
    };
    let pressure_scale = picture_pressure_scale(scene, &sim);
    let mut failures = Vec::new();
    let mut animation = None;
    if setup.animation {
        let frames = output_times(scene.run.t_end, scene.run.frame_interval);
        match Animation::create(&args.out.join(ANIMATION), &sim, frames, pressure_scale) {
            Ok(a) => animation = Some(a),
            Err(e) => failures.push(e),
        }
    }
    let mut outputs = SnapshotsAndPictures::new(
        &args.out,
        setup.snapshots.then_some(snapshot_dir),
        snapshot_every(scene),
        picture_times,
        pressure_scale,
        animation,
    );
    let times = output_times(scene.run.t_end, scene.run.output_interval);
    let mut series = TimeSeries::new(&sim.observables());
    let progress = progress_bar();
    let error = step_through_outputs(
        &mut sim,
        &times,
        &scene.run,
        &mut series,
        &mut outputs,
        &progress,
    );
    progress.finish_and_clear();
    let wall_time = started.elapsed().as_secs_f64();

    let mut summary = summarise(&sim, &setup, &series, wall_time, error.clone());
    match outputs.finish_animation() {
        Ok(frames) => summary.animation_frames = frames,
        Err(e) => failures.push(e),
    }
    failures.extend(write_results(
        &args.out,
        &series,
        &outputs.pvd,
        &summary,
        &setup,
    ));
    report(&sim, &summary, &failures, error.as_deref(), &args.out)
}

/// Reads the scene (with `--set`), its reference penetration (relative to the scene file) and creates
/// the output folder; the message says what failed.
fn read_scene_and_prepare_output_folder(args: &RunArgs) -> Result<RunSetup, String> {
    let scene = load_scene(args.scene.as_deref(), &args.overrides)?;
    let scene_dir = args
        .scene
        .as_deref()
        .and_then(Path::parent)
        .map(Path::to_path_buf)
        .unwrap_or_default();
    let reference = match &scene.run.reference_penetration {
        Some(file) => Some(
            reference_data::read_penetration(&scene_dir.join(file))
                .map_err(|message| format!("scene key `run.reference_penetration`: {message}"))?,
        ),
        None => None,
    };
    std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;
    let mut picture_times = scene.run.picture_times.clone();
    picture_times.extend(&args.picture_times);
    picture_times.sort_by(f64::total_cmp);
    Ok(RunSetup {
        plots: scene.run.plots && !args.no_plots,
        snapshots: !args.no_snapshots,
        animation: scene.run.plots
            && !args.no_plots
            && !args.no_animation
            && scene.run.frame_interval > 0.0,
        picture_times,
        reference,
        scene_name: args
            .scene
            .as_ref()
            .map_or("default".to_string(), |p| p.display().to_string()),
        scene,
    })
}

/// A snapshot every this many output rows (`run.snapshot_interval` rounded to whole output intervals);
/// never, but for the first and the last, when the interval is 0.
fn snapshot_every(scene: &Scene) -> usize {
    if scene.run.snapshot_interval > 0.0 {
        (scene.run.snapshot_interval / scene.run.output_interval)
            .round()
            .max(1.0) as usize
    } else {
        usize::MAX
    }
}

/// The top of the pictures' pressure colour scale: hydrostatic pressure under the initial water's highest
/// particle plus 0.1 m, capped at the basin's height.
fn picture_pressure_scale(scene: &Scene, sim: &Simulation) -> f64 {
    let highest_water = sim.particles().position[..sim.particles().fluid_count]
        .iter()
        .map(|p| p.y)
        .fold(0.0, f64::max);
    scene.fluid.density * scene.fluid.gravity * scene.basin.height.min(highest_water + 0.1)
}

/// The terminal's progress bar, in thousandths of t_end.
fn progress_bar() -> ProgressBar {
    let progress = ProgressBar::new(1000);
    progress.set_style(
        ProgressStyle::with_template(
            "{bar:40.cyan/blue} {msg} [{elapsed_precise} elapsed, {eta} left]",
        )
        .expect("valid template"),
    );
    progress
}

/// What summary.json reports: cost, particle counts, how far the run got and its metrics.
fn summarise(
    sim: &Simulation,
    setup: &RunSetup,
    series: &TimeSeries,
    wall_time: f64,
    error: Option<String>,
) -> Summary {
    let state = sim.state();
    let particles = sim.particles();
    let mut summary = Summary {
        scene: setup.scene_name.clone(),
        wall_time_s: wall_time,
        steps: state.steps,
        fluid_particles: particles.fluid_count,
        total_particles: particles.len(),
        dx: sim.scene().numerics.dx,
        t_end: setup.scene.run.t_end,
        t_reached: sim.time(),
        ppe_iterations_mean: state.ppe_iterations_total as f64 / (state.steps.max(1) as f64),
        ns_per_particle_step: wall_time * 1e9
            / (state.steps.max(1) as f64 * particles.len() as f64),
        threads: sim.threads(),
        particles_reflected: state.particles_reflected,
        step_limits: sim.step_limit_counts().clone(),
        error,
        ..Default::default()
    };
    if let Some(reference) = &setup.reference {
        add_penetration_rms(series, reference, &mut summary);
    }
    add_reference_metrics(sim, series, &mut summary);
    summary
}

/// `penetration_rms_m`: the penetration's rms error against the reference points up to t = 0.12 s.
fn add_penetration_rms(series: &TimeSeries, reference: &[(f64, f64)], summary: &mut Summary) {
    let t_col = series.column("t").unwrap_or_default();
    let Some(penetration) = series.column("penetration") else {
        return;
    };
    let up_to_012: Vec<(f64, f64)> = reference
        .iter()
        .copied()
        .filter(|&(t, _)| t <= 0.12 + 1e-9)
        .collect();
    if let Some(rms) = reference_data::penetration_rms(&t_col, &penetration, &up_to_012) {
        summary.metrics.insert("penetration_rms_m".into(), rms);
    }
}

/// Writes timeseries.csv, particles.pvd, summary.json and the plots; returns what could not be written.
fn write_results(
    out: &Path,
    series: &TimeSeries,
    pvd: &[(f64, String)],
    summary: &Summary,
    setup: &RunSetup,
) -> Vec<String> {
    let mut failures = Vec::new();
    if let Err(e) = series.write(&out.join("timeseries.csv")) {
        failures.push(e);
    }
    if setup.snapshots && !pvd.is_empty() {
        if let Err(e) = vtk_writer::write_pvd(pvd, &out.join("particles.pvd")) {
            failures.push(e);
        }
    }
    match serde_json::to_string_pretty(summary) {
        Ok(text) => {
            if let Err(e) = std::fs::write(out.join("summary.json"), text + "\n") {
                failures.push(e.to_string());
            }
        }
        Err(e) => failures.push(e.to_string()),
    }
    if setup.plots {
        if let Err(e) = draw_plots(series, out, setup.reference.as_deref()) {
            failures.push(format!("plots: {e}"));
        }
    }
    failures
}

/// Prints the failures, the run's cost and its penetration error, and picks the exit code.
fn report(
    sim: &Simulation,
    summary: &Summary,
    failures: &[String],
    error: Option<&str>,
    out: &Path,
) -> ExitCode {
    for f in failures {
        eprintln!("error: {f}");
    }
    eprintln!(
        "{} steps in {:.1} s ({:.0} ns per particle-step, {:.1} PPE iterations per step), outputs in {}",
        summary.steps,
        summary.wall_time_s,
        summary.ns_per_particle_step,
        summary.ppe_iterations_mean,
        out.display()
    );
    if let Some(rms) = summary.metrics.get("penetration_rms_m") {
        eprintln!("penetration rms error against the reference: {rms:.4} m");
    }
    if let Some(e) = error {
        eprintln!("error: the run stopped at t = {:.4} s: {e}", sim.time());
        return ExitCode::from(1);
    }
    if failures.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
