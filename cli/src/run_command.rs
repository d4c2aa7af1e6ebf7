//! `plunge run`: the standalone run loop and its outputs.

use crate::plots::{line_plot, Series};
use crate::reference_data;
use crate::summary::Summary;
use crate::timeseries::TimeSeries;
use crate::{particle_picture, vtk_writer};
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

/// Output times k·Δ (computed, not summed, so they do not drift), ending exactly at t_end.
fn output_times(t_end: f64, interval: f64) -> Vec<f64> {
    let count = (t_end / interval - 1e-9).ceil().max(0.0) as usize;
    let mut times: Vec<f64> = (0..=count)
        .map(|k| (k as f64 * interval).min(t_end))
        .collect();
    times.dedup();
    times
}

pub fn run(args: RunArgs) -> ExitCode {
    let scene = match load_scene(args.scene.as_deref(), &args.overrides) {
        Ok(s) => s,
        Err(message) => {
            eprintln!("error: {message}");
            return ExitCode::from(2);
        }
    };
    let scene_dir = args
        .scene
        .as_deref()
        .and_then(Path::parent)
        .map(Path::to_path_buf)
        .unwrap_or_default();
    let reference = match &scene.run.reference_penetration {
        Some(file) => match reference_data::read_penetration(&scene_dir.join(file)) {
            Ok(points) => Some(points),
            Err(message) => {
                eprintln!("error: scene key `run.reference_penetration`: {message}");
                return ExitCode::from(2);
            }
        },
        None => None,
    };
    if let Err(e) = std::fs::create_dir_all(&args.out) {
        eprintln!("error: cannot create {}: {e}", args.out.display());
        return ExitCode::from(2);
    }
    let plots = scene.run.plots && !args.no_plots;
    let snapshots = !args.no_snapshots;
    let mut picture_times = scene.run.picture_times.clone();
    picture_times.extend(&args.picture_times);
    picture_times.sort_by(f64::total_cmp);

    let t_end = scene.run.t_end;
    let interval = scene.run.output_interval;
    let snapshot_every = if scene.run.snapshot_interval > 0.0 {
        (scene.run.snapshot_interval / interval).round().max(1.0) as usize
    } else {
        usize::MAX
    };
    let scene_name = args
        .scene
        .as_ref()
        .map_or("default".to_string(), |p| p.display().to_string());
    let started = Instant::now();
    let mut sim = match Simulation::new(scene.clone()) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let hydrostatic_max = scene.fluid.density
        * scene.fluid.gravity
        * scene.basin.height.min(
            sim.particles().position[..sim.particles().fluid_count]
                .iter()
                .map(|p| p.y)
                .fold(0.0, f64::max)
                + 0.1,
        );

    let snapshot_dir = args.out.join("snapshots");
    if snapshots {
        if let Err(e) = std::fs::create_dir_all(&snapshot_dir) {
            eprintln!("error: cannot create {}: {e}", snapshot_dir.display());
            return ExitCode::from(2);
        }
    }
    let progress = ProgressBar::new(1000);
    progress.set_style(
        ProgressStyle::with_template(
            "{bar:40.cyan/blue} {msg} [{elapsed_precise} elapsed, {eta} left]",
        )
        .expect("valid template"),
    );
    let times = output_times(t_end, interval);
    let mut series = TimeSeries::new(&sim.observables());
    let mut pvd = Vec::new();
    let mut pictures = picture_times.iter().peekable();
    let mut error = None;
    // Unless `run.step_to_outputs` asks for it, the solver takes its own stable steps and does not land on
    // output times: landing on every 1 ms cut the steps to n equal ones per interval, up to a third shorter
    // than stable (318 against 245 steps for the Greenhow & Lin entry at dx = 5 mm). Each output row is then
    // interpolated between the two states around its time; snapshots and pictures are of the state at the
    // end of the step that reached their time.
    let land_on_outputs = scene.run.step_to_outputs;
    let snapshot = |sim: &Simulation, index: usize, pvd: &mut Vec<(f64, String)>| {
        let file = format!("particles_{index:06}.vtu");
        if let Err(e) = vtk_writer::write_vtu(sim, &snapshot_dir.join(&file)) {
            eprintln!("warning: {e}");
        }
        pvd.push((sim.time(), file));
    };
    // Renders the pictures whose times are at or before `t`, from the present state.
    let render_pictures =
        |sim: &Simulation,
         t: f64,
         pictures: &mut std::iter::Peekable<std::slice::Iter<'_, f64>>| {
            while plots && pictures.peek().is_some_and(|&&tp| tp <= t + 1e-12) {
                let tp = pictures.next().copied().unwrap_or(t);
                let path = args.out.join(format!("picture_t{:.3}.png", tp));
                if let Err(e) = particle_picture::render(sim, &path, hydrostatic_max) {
                    eprintln!("warning: picture: {e}");
                }
            }
        };
    // The observables of the present state, once computed (a step that ends on an output is the state
    // before the next one that does).
    let mut present = Some(sim.observables());
    series.push(present.as_ref().expect("just computed"));
    if snapshots {
        snapshot(&sim, 0, &mut pvd);
    }
    render_pictures(&sim, 0.0, &mut pictures);
    let mut k = 1; // the next output time to write (times[0] = 0 is the initial row)
    let mut written = 1; // outputs before this one have had their snapshot decided
    while k < times.len() {
        let t = if land_on_outputs {
            if let Err(e) = sim.advance_to(times[k]) {
                error = Some(e.to_string());
                break;
            }
            series.push(&sim.observables());
            k += 1;
            times[k - 1]
        } else {
            let now = sim.time();
            let remaining = t_end - now;
            if remaining <= 1e-12 * t_end.max(1.0) {
                // At the end to rounding: the outputs left are of this state.
                let o = present.take().unwrap_or_else(|| sim.observables());
                while k < times.len() {
                    series.push_between(&o, &o, times[k]);
                    k += 1;
                }
                break;
            }
            let stable = sim.stable_dt();
            // The last steps split what is left into one or two equal steps, so that none is tiny.
            let dt = if remaining <= stable * (1.0 + 1e-9) {
                remaining
            } else if remaining < 2.0 * stable {
                0.5 * remaining
            } else {
                stable
            };
            let t = if dt == remaining { t_end } else { now + dt };
            let before = (t >= times[k] - 1e-12)
                .then(|| present.take().unwrap_or_else(|| sim.observables()));
            if let Err(e) = sim.advance_by(dt) {
                error = Some(e.to_string());
                break;
            }
            present = None;
            let Some(before) = before else { continue };
            let after = sim.observables();
            while k < times.len() && times[k] <= t + 1e-12 {
                series.push_between(&before, &after, times[k]);
                k += 1;
            }
            present = Some(after);
            t
        };
        if snapshots && ((written..k).any(|i| i % snapshot_every == 0) || k == times.len()) {
            snapshot(&sim, k - 1, &mut pvd);
        }
        written = k;
        render_pictures(&sim, t, &mut pictures);
        progress.set_position(((t / t_end.max(1e-12)) * 1000.0) as u64);
        progress.set_message(format!(
            "t = {t:.3}/{t_end:.3} s, {} steps",
            sim.state().steps
        ));
    }
    progress.finish_and_clear();
    let wall_time = started.elapsed().as_secs_f64();

    let state = sim.state();
    let particles = sim.particles();
    let mut summary = Summary {
        scene: scene_name,
        wall_time_s: wall_time,
        steps: state.steps,
        fluid_particles: particles.fluid_count,
        total_particles: particles.len(),
        dx: sim.scene().numerics.dx,
        t_end,
        t_reached: sim.time(),
        ppe_iterations_mean: state.ppe_iterations_total as f64 / (state.steps.max(1) as f64),
        ns_per_particle_step: wall_time * 1e9
            / (state.steps.max(1) as f64 * particles.len() as f64),
        threads: sim.threads(),
        particles_reflected: state.particles_reflected,
        error: error.clone(),
        ..Default::default()
    };
    let t_col = series.column("t").unwrap_or_default();
    let penetration = series.column("penetration");
    if let (Some(reference), Some(pen)) = (&reference, &penetration) {
        let up_to_012: Vec<(f64, f64)> = reference
            .iter()
            .copied()
            .filter(|&(t, _)| t <= 0.12 + 1e-9)
            .collect();
        if let Some(rms) = reference_data::penetration_rms(&t_col, pen, &up_to_012) {
            summary.metrics.insert("penetration_rms_m".into(), rms);
        }
    }

    add_reference_metrics(&sim, &series, &mut summary);

    let mut failures = Vec::new();
    if let Err(e) = series.write(&args.out.join("timeseries.csv")) {
        failures.push(e);
    }
    if snapshots && !pvd.is_empty() {
        if let Err(e) = vtk_writer::write_pvd(&pvd, &args.out.join("particles.pvd")) {
            failures.push(e);
        }
    }
    match serde_json::to_string_pretty(&summary) {
        Ok(text) => {
            if let Err(e) = std::fs::write(args.out.join("summary.json"), text + "\n") {
                failures.push(e.to_string());
            }
        }
        Err(e) => failures.push(e.to_string()),
    }
    if plots {
        if let Err(e) = draw_plots(&series, &args.out, reference.as_deref()) {
            failures.push(format!("plots: {e}"));
        }
    }
    for f in &failures {
        eprintln!("error: {f}");
    }
    eprintln!(
        "{} steps in {:.1} s ({:.0} ns per particle-step, {:.1} PPE iterations per step), outputs in {}",
        summary.steps,
        wall_time,
        summary.ns_per_particle_step,
        summary.ppe_iterations_mean,
        args.out.display()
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

fn draw_plots(
    series: &TimeSeries,
    out: &Path,
    reference: Option<&[(f64, f64)]>,
) -> Result<(), String> {
    let t = series.column("t").unwrap_or_default();
    let pairs = |name: &str, shift: f64| -> Vec<(f64, f64)> {
        series
            .column(name)
            .map(|v| t.iter().zip(v).map(|(&a, b)| (a - shift, b)).collect())
            .unwrap_or_default()
    };
    line_plot(
        &out.join("wall_loads.png"),
        "Pressure load on the walls",
        "t [s]",
        "force [N/m]",
        &[
            Series::line("left wall", pairs("wall_left_force", 0.0)),
            Series::line("right wall", pairs("wall_right_force", 0.0)),
        ],
    )?;
    line_plot(
        &out.join("runup.png"),
        "Water level at the walls",
        "t [s]",
        "level [m]",
        &[
            Series::line("left wall", pairs("runup_left", 0.0)),
            Series::line("right wall", pairs("runup_right", 0.0)),
        ],
    )?;
    line_plot(
        &out.join("kinetic_energy.png"),
        "Energy of the fluid",
        "t [s]",
        "E [J/m]",
        &[
            Series::line("kinetic energy", pairs("kinetic_energy", 0.0)),
            Series::line(
                "mechanical energy - its start value",
                mechanical_energy_change(series),
            ),
        ],
    )?;
    if series.column("surge_front").is_some() {
        line_plot(
            &out.join("surge_front.png"),
            "Surge front",
            "t [s]",
            "x [m]",
            &[Series::line("front", pairs("surge_front", 0.0))],
        )?;
    }
    if let Some(pen) = series.column("penetration") {
        // t = 0 at first contact, as in the literature.
        let contact = reference_data::contact_time(&t, &pen).unwrap_or(0.0);
        let label = if contact > 0.0 {
            format!("t − {contact:.4} s (contact) [s]")
        } else {
            "t [s]".to_string()
        };
        let mut lines = vec![Series::line("plunge", pairs("penetration", contact))];
        if let Some(points) = reference {
            lines.push(Series::markers("Greenhow & Lin (1983)", points.to_vec()));
        }
        line_plot(
            &out.join("penetration.png"),
            "Penetration",
            &label,
            "H [m]",
            &lines,
        )?;
        line_plot(
            &out.join("center_height.png"),
            "Height of the cylinder's centre",
            &label,
            "y [m]",
            &[Series::line("centre", pairs("body_y", contact))],
        )?;
        line_plot(
            &out.join("force.png"),
            "Hydrodynamic force on the cylinder",
            &label,
            "F [N/m]",
            &[
                Series::line("F_x", pairs("force_x", contact)),
                Series::line("F_y", pairs("force_y", contact)),
            ],
        )?;
    }
    Ok(())
}

/// Errors against closed-form answers, where the scene has one: hydrostatics for a still layer without a
/// body, buoyancy for a fixed, fully submerged body (settled: the second half of the run).
fn add_reference_metrics(sim: &Simulation, series: &TimeSeries, summary: &mut Summary) {
    let scene = sim.scene();
    let (rho, g, d) = (
        scene.fluid.density,
        scene.fluid.gravity,
        scene.basin.water_depth,
    );
    if scene.basin.water_blocks.is_empty() && d > 0.0 {
        let p = sim.particles();
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..p.fluid_count {
            let exact = rho * g * (d - p.position[i].y);
            num += (p.pressure[i] - exact).powi(2);
            den += exact * exact;
        }
        if scene.body.is_none() {
            summary
                .metrics
                .insert("hydrostatic_pressure_error".into(), (num / den).sqrt());
            let exact = 0.5 * rho * g * d * d;
            let right = sim.observables().wall_right_force;
            summary
                .metrics
                .insert("right_wall_force_error".into(), (right - exact) / exact);
        }
    }
    if let Some(body) = &scene.body {
        let submerged = body.center[1] + body.radius < d;
        if body.motion == plunge::scene::BodyMotion::Fixed && submerged {
            let t = series.column("t").unwrap_or_default();
            let fy = series.column("force_y").unwrap_or_default();
            let fx = series.column("force_x").unwrap_or_default();
            let half = 0.5 * scene.run.t_end;
            let settled: Vec<usize> = (0..t.len()).filter(|&k| t[k] >= half).collect();
            if !settled.is_empty() {
                let n = settled.len() as f64;
                let mean_y = settled.iter().map(|&k| fy[k]).sum::<f64>() / n;
                let mean_x = settled.iter().map(|&k| fx[k]).sum::<f64>() / n;
                let noise = (settled
                    .iter()
                    .map(|&k| (fy[k] - mean_y).powi(2))
                    .sum::<f64>()
                    / n)
                    .sqrt();
                let exact = rho * g * std::f64::consts::PI * body.radius * body.radius;
                summary
                    .metrics
                    .insert("buoyancy_error".into(), (mean_y - exact) / exact);
                summary
                    .metrics
                    .insert("buoyancy_horizontal".into(), mean_x / exact);
                summary
                    .metrics
                    .insert("buoyancy_noise".into(), noise / mean_y.abs().max(1e-12));
            }
        }
    }
}

/// (kinetic + potential energy of the fluid) minus its first value, per output row.
fn mechanical_energy_change(series: &TimeSeries) -> Vec<(f64, f64)> {
    let (Some(t), Some(k), Some(p)) = (
        series.column("t"),
        series.column("kinetic_energy"),
        series.column("potential_energy"),
    ) else {
        return Vec::new();
    };
    let start = k.first().copied().unwrap_or(0.0) + p.first().copied().unwrap_or(0.0);
    t.iter()
        .zip(k.iter().zip(&p))
        .map(|(&t, (&k, &p))| (t, k + p - start))
        .collect()
}
