//! The stepping loop of `plunge run`: a row of the time series per output time, snapshots and pictures
//! on the way.

use crate::animation::Animation;
use crate::timeseries::TimeSeries;
use crate::{particle_picture, vtk_writer};
use indicatif::ProgressBar;
use plunge::scene::Run;
use plunge::{Observables, Simulation};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Output times k·Δ (computed, not summed, so they do not drift), ending exactly at t_end.
pub fn output_times(t_end: f64, interval: f64) -> Vec<f64> {
    let count = (t_end / interval - 1e-9).ceil().max(0.0) as usize;
    let mut times: Vec<f64> = (0..=count)
        .map(|k| (k as f64 * interval).min(t_end))
        .collect();
    times.dedup();
    times
}

/// The VTK snapshots and PNG particle pictures written while the run steps, and the snapshot list
/// for particles.pvd.
pub struct SnapshotsAndPictures<'a> {
    out: &'a Path,
    /// Where the snapshots go; `None` writes none.
    snapshot_dir: Option<PathBuf>,
    /// A snapshot at every output row whose index is a multiple of this (and at the last).
    snapshot_every: usize,
    /// The picture times not rendered yet, in order.
    pictures: std::iter::Peekable<std::slice::Iter<'a, f64>>,
    /// The top of the pictures' pressure colour scale, Pa.
    pressure_scale: f64,
    /// (time, file name) of every snapshot written, for particles.pvd.
    pub pvd: Vec<(f64, String)>,
    /// animation.gif while it is written; `None` without one, or after it failed.
    animation: Option<Animation>,
    /// Why animation.gif could not be written, if it could not.
    animation_error: Option<String>,
}

impl<'a> SnapshotsAndPictures<'a> {
    /// `picture_times` sorted; empty when no pictures are to be drawn.
    pub fn new(
        out: &'a Path,
        snapshot_dir: Option<PathBuf>,
        snapshot_every: usize,
        picture_times: &'a [f64],
        pressure_scale: f64,
        animation: Option<Animation>,
    ) -> Self {
        Self {
            out,
            snapshot_dir,
            snapshot_every,
            pictures: picture_times.iter().peekable(),
            pressure_scale,
            pvd: Vec::new(),
            animation,
            animation_error: None,
        }
    }

    /// Ends animation.gif: the number of frames written, `Ok(None)` without an animation, or why it
    /// could not be written.
    pub fn finish_animation(&mut self) -> Result<Option<usize>, String> {
        if let Some(e) = self.animation_error.take() {
            return Err(e);
        }
        self.animation.take().map(Animation::finish).transpose()
    }

    /// Writes `particles_{index}.vtu` of the present state (a failure is a warning: the run goes on).
    fn snapshot(&mut self, sim: &Simulation, index: usize) {
        let Some(dir) = &self.snapshot_dir else {
            return;
        };
        let file = format!("particles_{index:06}.vtu");
        if let Err(e) = vtk_writer::write_vtu(sim, &dir.join(&file)) {
            eprintln!("warning: {e}");
        }
        self.pvd.push((sim.time(), file));
    }

    /// A snapshot of the present state if one of the output rows `written..next` falls on the snapshot
    /// interval, or if `next` is past the last row.
    fn snapshot_if_due(&mut self, sim: &Simulation, written: usize, next: usize, rows: usize) {
        if (written..next).any(|i| i % self.snapshot_every == 0) || next == rows {
            self.snapshot(sim, next - 1);
        }
    }

    /// Renders the pictures and animation frames whose times are at or before `t`, from the present
    /// state.
    fn render_pictures_up_to(&mut self, sim: &Simulation, t: f64) {
        if let Some(animation) = &mut self.animation {
            if let Err(e) = animation.frames_up_to(sim, t) {
                self.animation_error = Some(e);
                self.animation = None;
            }
        }
        while self.pictures.peek().is_some_and(|&&tp| tp <= t + 1e-12) {
            let tp = self.pictures.next().copied().unwrap_or(t);
            let path = self.out.join(format!("picture_t{:.3}.png", tp));
            if let Err(e) = particle_picture::render(sim, &path, self.pressure_scale) {
                eprintln!("warning: picture: {e}");
            }
        }
    }
}

/// How a step of the loop ended.
enum StepEnd {
    /// It reached time t and wrote the rows up to it.
    Reached(f64),
    /// It crossed no output time.
    BeforeNextOutput,
    /// Every row is written.
    AllRowsWritten,
}

/// Steps `sim` through the output `times` (times[0] = 0, the present state; the last one `run.t_end`),
/// pushing a row per time to `series` and writing snapshots and pictures on the way; returns the
/// error that stopped the run, if one did.
///
/// Unless `run.step_to_outputs` asks for it, the solver takes its own stable steps
/// and does not land on output times: landing on every 1 ms cut the steps to n equal ones per interval,
/// up to a third shorter than stable (318 against 245 steps for the Greenhow & Lin entry at dx = 5 mm).
/// Each output row is then interpolated between the two states around its time; snapshots and pictures
/// are of the state at the end of the step that reached their time.
pub fn step_through_outputs(
    sim: &mut Simulation,
    times: &[f64],
    run: &Run,
    series: &mut TimeSeries,
    outputs: &mut SnapshotsAndPictures,
    progress: &ProgressBar,
) -> Option<String> {
    let t_end = run.t_end;
    // The observables of the present state, once computed (a step that ends on an output is the state
    // before the next one that does).
    let mut present = Some(sim.observables());
    series.push(present.as_ref().expect("just computed"));
    outputs.snapshot(sim, 0);
    outputs.render_pictures_up_to(sim, 0.0);
    let mut next = 1; // the next output time to write (times[0] = 0 is the initial row)
    let mut written = 1; // outputs before this one have had their snapshot decided
                         // Without a terminal the bar is hidden: a line every PLAIN_PROGRESS_EVERY instead, so that a run in
                         // the background (a log file, a script's pipe) shows how far it got and what holds its steps short.
    let plain = !std::io::stderr().is_terminal();
    let mut last_line = Instant::now();
    while next < times.len() {
        let step = if run.step_to_outputs {
            step_to_output(sim, times, &mut next, series)
        } else {
            free_step(sim, times, t_end, &mut next, &mut present, series)
        };
        let t = match step {
            Ok(StepEnd::Reached(t)) => t,
            Ok(StepEnd::BeforeNextOutput) => continue,
            Ok(StepEnd::AllRowsWritten) => {
                // The run is at t_end to rounding: the frames left are of this state.
                outputs.render_pictures_up_to(sim, t_end);
                break;
            }
            Err(e) => return Some(e),
        };
        outputs.snapshot_if_due(sim, written, next, times.len());
        written = next;
        outputs.render_pictures_up_to(sim, t);
        progress.set_position(((t / t_end.max(1e-12)) * 1000.0) as u64);
        // The step's length beside the count: a run whose Δt collapses (a particle thrown out of a
        // splash, docs/robustness.md) shows it here instead of only slowing down.
        progress.set_message(format!(
            "t = {t:.3}/{t_end:.3} s, {} steps, Δt = {:.2e} s",
            sim.state().steps,
            sim.state().last_dt
        ));
        if plain && last_line.elapsed() >= PLAIN_PROGRESS_EVERY {
            last_line = Instant::now();
            eprintln!(
                "t = {t:.4}/{t_end:.4} s, {} steps, Δt = {:.2e} s, next step limited by {:?}",
                sim.state().steps,
                sim.state().last_dt,
                sim.step_limit().1
            );
        }
    }
    None
}

/// Wall time between two progress lines when stderr is not a terminal.
const PLAIN_PROGRESS_EVERY: Duration = Duration::from_secs(30);

/// Advances to the next output time (sub-steps landing on it) and writes its row.
fn step_to_output(
    sim: &mut Simulation,
    times: &[f64],
    next: &mut usize,
    series: &mut TimeSeries,
) -> Result<StepEnd, String> {
    sim.advance_to(times[*next]).map_err(|e| e.to_string())?;
    series.push(&sim.observables());
    *next += 1;
    Ok(StepEnd::Reached(times[*next - 1]))
}

/// One stable step of the solver's own (the last ones split what is left into one or two equal steps,
/// so that none is tiny); writes the rows of the output times it crossed, interpolated between the
/// states before and after it. `present` holds the observables of the present state when they are
/// known, and is left with those of the new state when it ended on a row.
fn free_step(
    sim: &mut Simulation,
    times: &[f64],
    t_end: f64,
    next: &mut usize,
    present: &mut Option<Observables>,
    series: &mut TimeSeries,
) -> Result<StepEnd, String> {
    let now = sim.time();
    let remaining = t_end - now;
    if remaining <= 1e-12 * t_end.max(1.0) {
        // At the end to rounding: the outputs left are of this state.
        let o = present.take().unwrap_or_else(|| sim.observables());
        while *next < times.len() {
            series.push_between(&o, &o, times[*next]);
            *next += 1;
        }
        return Ok(StepEnd::AllRowsWritten);
    }
    let stable = sim.stable_dt();
    let dt = if remaining <= stable * (1.0 + 1e-9) {
        remaining
    } else if remaining < 2.0 * stable {
        0.5 * remaining
    } else {
        stable
    };
    let t = if dt == remaining { t_end } else { now + dt };
    let before =
        (t >= times[*next] - 1e-12).then(|| present.take().unwrap_or_else(|| sim.observables()));
    sim.advance_by(dt).map_err(|e| e.to_string())?;
    *present = None;
    let Some(before) = before else {
        return Ok(StepEnd::BeforeNextOutput);
    };
    let after = sim.observables();
    while *next < times.len() && times[*next] <= t + 1e-12 {
        series.push_between(&before, &after, times[*next]);
        *next += 1;
    }
    *present = Some(after);
    Ok(StepEnd::Reached(t))
}
