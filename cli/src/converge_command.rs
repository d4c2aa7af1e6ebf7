//! `plunge converge`: runs a scene at several spacings, one after the other, and estimates the
//! discretisation error of every scalar the runs report (grid_convergence.rs: Celik et al. 2008).

use crate::converge_report::{write_report, Quantity};
use crate::grid_convergence::estimate;
use crate::run_command::{self, load_scene, RunArgs};
use crate::run_folder::RunFolder;
use plunge::Scene;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args, Debug)]
pub struct ConvergeArgs {
    /// Scene file (TOML); the embedded default when left out.
    pub scene: Option<PathBuf>,
    /// Particle spacings to run, in metres, comma-separated (e.g. 0.02,0.01,0.005).
    #[arg(long, value_delimiter = ',')]
    pub dx: Vec<f64>,
    /// Already-written run folders of this scene (`plunge run --out`) to use instead of running their
    /// spacing again; their dx is read from their summary.json.
    #[arg(long, value_delimiter = ',')]
    pub runs: Vec<PathBuf>,
    /// Override a scene key for every run: --set run.t_end=0.5 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub overrides: Vec<String>,
    /// Times after the body's first contact (s) at which to compare the penetration, comma-separated.
    #[arg(long, value_delimiter = ',')]
    pub times: Vec<f64>,
    /// Output folder: one run folder per spacing (dx_<mm>mm), convergence.json, convergence.md, plots.
    #[arg(long, default_value = "out/converge")]
    pub out: PathBuf,
    /// Accept spacings that do not divide the basin (the surface then sits up to dx/2 off).
    #[arg(long)]
    pub allow_offset: bool,
}

/// Exit code 2: nothing could be compared (bad arguments, a run that could not start).
const USAGE: u8 = 2;

pub fn run(args: ConvergeArgs) -> ExitCode {
    match converge(&args) {
        Ok(all_monotone) => {
            if !all_monotone {
                eprintln!(
                    "note: some quantities do not converge monotonically over the three finest spacings; \
                     convergence.md gives only their finest difference"
                );
            }
            ExitCode::SUCCESS
        }
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(USAGE)
        }
    }
}

/// Runs what is missing, reads every run back and writes the report; Ok(whether every estimable
/// quantity is monotone).
fn converge(args: &ConvergeArgs) -> Result<bool, String> {
    let scene = load_scene(args.scene.as_deref(), &args.overrides)?;
    let given: Vec<RunFolder> = args
        .runs
        .iter()
        .map(|d| RunFolder::read(d))
        .collect::<Result<_, _>>()?;
    let given_dx: Vec<f64> = given
        .iter()
        .map(|r| {
            r.dx()
                .ok_or_else(|| format!("{}: summary.json has no dx", r.folder.display()))
        })
        .collect::<Result<_, _>>()?;
    let to_run: Vec<f64> = args
        .dx
        .iter()
        .copied()
        .filter(|dx| !given_dx.iter().any(|g| same_spacing(*g, *dx)))
        .collect();
    let mut all_dx: Vec<f64> = given_dx.iter().chain(&to_run).copied().collect();
    all_dx.sort_by(f64::total_cmp);
    all_dx.dedup_by(|a, b| same_spacing(*a, *b));
    if all_dx.len() < 3 {
        return Err(format!(
            "{} spacing(s) given; an error estimate needs three (--dx and --runs together)",
            all_dx.len()
        ));
    }
    for &dx in &all_dx {
        if !(dx > 0.0 && dx.is_finite()) {
            return Err(format!(
                "--dx {dx}: a spacing must be a positive number of metres"
            ));
        }
        if !args.allow_offset {
            check_divides_basin(&scene, dx)?;
        }
    }
    // Every run's scene is checked before the first one starts.
    for &dx in &to_run {
        load_scene(args.scene.as_deref(), &with_dx(&args.overrides, dx))?;
    }
    std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;
    let mut runs = given;
    for (k, &dx) in to_run.iter().enumerate() {
        let folder = args.out.join(format!("dx_{}mm", dx * 1e3));
        eprintln!(
            "converge: run {} of {}, dx = {} mm, into {}",
            k + 1,
            to_run.len(),
            dx * 1e3,
            folder.display()
        );
        run_command::run(RunArgs {
            scene: args.scene.clone(),
            out: folder.clone(),
            overrides: with_dx(&args.overrides, dx),
            no_plots: true,
            no_snapshots: true,
            picture_times: Vec::new(),
            no_animation: true,
        });
        // A run that stopped early still wrote its outputs up to then; one that could not start did not.
        runs.push(RunFolder::read(&folder).map_err(|e| format!("the run at dx = {dx} m: {e}"))?);
    }
    runs.sort_by(|a, b| a.dx().unwrap_or(0.0).total_cmp(&b.dx().unwrap_or(0.0)));
    let quantities = quantities(&runs, &args.times);
    let all_monotone = quantities.iter().all(|q| {
        q.estimate
            .as_ref()
            .is_none_or(|e| e.convergence == crate::grid_convergence::Convergence::Monotone)
    });
    let scene_name = args
        .scene
        .as_ref()
        .map_or("default".to_string(), |p| p.display().to_string());
    let written = write_report(&args.out, &scene_name, &args.overrides, &runs, &quantities)?;
    eprintln!("wrote {}", written.join(", "));
    Ok(all_monotone)
}

/// Every scalar the runs report, with its values from fine to coarse and its error estimate.
fn quantities(runs: &[RunFolder], times: &[f64]) -> Vec<Quantity> {
    let per_run: Vec<_> = runs.iter().map(|r| r.scalars(times)).collect();
    let Some(first) = per_run.first() else {
        return Vec::new();
    };
    first
        .iter()
        .filter_map(|s| {
            let values: Vec<Option<f64>> = per_run
                .iter()
                .map(|scalars| {
                    scalars
                        .iter()
                        .find(|o| o.name == s.name)
                        .and_then(|o| o.value)
                })
                .collect();
            // A scalar no run reaches is left out (e.g. a penetration time past every run's end).
            values.iter().any(Option::is_some).then(|| {
                let samples: Vec<(f64, f64)> = runs
                    .iter()
                    .zip(&values)
                    .filter_map(|(r, v)| Some((r.dx()?, (*v)?)))
                    .collect();
                Quantity {
                    name: s.name.clone(),
                    unit: s.unit,
                    dx: runs.iter().map(|r| r.dx().unwrap_or(f64::NAN)).collect(),
                    values,
                    estimate: estimate(&samples),
                }
            })
        })
        .collect()
}

fn with_dx(overrides: &[String], dx: f64) -> Vec<String> {
    let mut all = overrides.to_vec();
    all.push(format!("numerics.dx={dx}"));
    all
}

/// Two spacings are the same within a part in 10⁹ (as written to and read from summary.json).
fn same_spacing(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// The lengths a spacing has to divide for the lattice to fill the water exactly: the basin's width,
/// the water depth, and each water block's sides and corners.
fn lattice_lengths(scene: &Scene) -> Vec<(String, f64)> {
    let b = &scene.basin;
    let mut lengths = vec![("basin.width".to_string(), b.width)];
    if b.water_depth > 0.0 {
        lengths.push(("basin.water_depth".to_string(), b.water_depth));
    }
    for (k, block) in b.water_blocks.iter().enumerate() {
        for (axis, [lo, hi]) in [("x", block.x), ("y", block.y)] {
            lengths.push((format!("basin.water_blocks[{k}].{axis}"), hi - lo));
            if lo != 0.0 {
                lengths.push((format!("basin.water_blocks[{k}].{axis}[0]"), lo));
            }
        }
    }
    lengths
}

/// Refuses a spacing that does not divide every lattice length, naming the spacings that do.
fn check_divides_basin(scene: &Scene, dx: f64) -> Result<(), String> {
    let lengths = lattice_lengths(scene);
    let off: Vec<String> = lengths
        .iter()
        .filter(|(_, l)| !divides(dx, *l))
        .map(|(name, l)| format!("{name} = {l} m"))
        .collect();
    if off.is_empty() {
        return Ok(());
    }
    Err(format!(
        "dx = {dx} m does not divide {} (the water's surface would sit up to dx/2 off); spacings from \
         1 to 25 mm that do: {} mm; or pass --allow-offset",
        off.join(", "),
        dividing_spacings_mm(&lengths)
            .iter()
            .map(|d| d.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    ))
}

fn divides(dx: f64, length: f64) -> bool {
    let n = length / dx;
    (n - n.round()).abs() <= 1e-6 * n.max(1.0)
}

/// The spacings between 1 and 25 mm that divide every length, on a 10 µm grid, coarse first.
fn dividing_spacings_mm(lengths: &[(String, f64)]) -> Vec<f64> {
    let unit = 1e-5;
    (100u32..=2500)
        .rev()
        .filter(|&k| lengths.iter().all(|(_, l)| divides(k as f64 * unit, *l)))
        .map(|k| k as f64 / 100.0)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_basin_is_divided_by_the_usual_spacings_only() {
        let scene = load_scene(None, &[]).unwrap();
        for dx in [0.02, 0.01, 0.005, 0.004, 0.0025] {
            assert!(check_divides_basin(&scene, dx).is_ok(), "{dx}");
        }
        let refused = check_divides_basin(&scene, 0.0075).unwrap_err();
        assert!(refused.contains("basin.width = 1 m"), "{refused}");
        assert!(!refused.contains("water_depth"), "{refused}");
        assert!(refused.contains("20, 12.5, 10,"), "{refused}");
        assert!(refused.contains("--allow-offset"), "{refused}");
    }
}
