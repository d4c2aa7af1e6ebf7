//! `plunge`: runs a scene standalone (time series, plots, particle snapshots) and packages the FMU.

mod animation;
mod converge_command;
mod converge_report;
mod fmu_package;
mod fonts;
mod grid_convergence;
mod particle_picture;
mod plots;
mod reference_data;
mod reference_metrics;
mod run_command;
mod run_folder;
mod run_loop;
mod run_plots;
mod summary;
mod timeseries;
mod vtk_writer;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "plunge",
    version,
    about = "2D incompressible SPH for rigid bodies entering water"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene and write timeseries.csv, summary.json, plots and snapshots.
    Run(run_command::RunArgs),
    /// Run a scene at several spacings and estimate the discretisation error of what it reports
    /// (Celik et al. 2008): convergence.json, convergence.md and plots.
    Converge(converge_command::ConvergeArgs),
    /// Package the FMI 2.0 (default) or 3.0 Co-Simulation FMU (after `cargo build --release`).
    Fmu {
        /// Where to write the .fmu (default: target/fmu/plunge.fmu, with --fmi-version 3
        /// target/fmu/plunge-fmi3.fmu).
        #[arg(long)]
        out: Option<PathBuf>,
        /// The FMI version of the FMU: 2 or 3 (the same library exports both).
        #[arg(long, default_value_t = 2)]
        fmi_version: u8,
    },
    /// Check a scene file (with overrides) and print it with every default filled in.
    Check {
        /// Scene file (TOML); the embedded default when left out.
        scene: Option<PathBuf>,
        /// Override a key: --set numerics.dx=0.01 (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        overrides: Vec<String>,
        /// Print the reference of every scene key (default, unit, meaning; docs/scenes.md) instead.
        #[arg(long)]
        keys: bool,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Run(args) => run_command::run(args),
        Command::Converge(args) => converge_command::run(args),
        Command::Fmu { out, fmi_version } => {
            let version = match fmu_package::FmiVersion::from_number(fmi_version) {
                Ok(version) => version,
                Err(message) => {
                    eprintln!("error: {message}");
                    return ExitCode::from(2);
                }
            };
            let root = workspace_root();
            let out = out.unwrap_or_else(|| fmu_package::default_fmu_path(&root, version));
            match fmu_package::package_fmu(&out, &root, version) {
                Ok(path) => {
                    eprintln!("wrote {}", path.display());
                    ExitCode::SUCCESS
                }
                Err(message) => {
                    eprintln!("error: {message}");
                    ExitCode::from(1)
                }
            }
        }
        Command::Check { keys: true, .. } => {
            print!("{}", plunge::scene::scene_keys_markdown());
            ExitCode::SUCCESS
        }
        Command::Check {
            scene, overrides, ..
        } => match run_command::load_scene(scene.as_deref(), &overrides) {
            Ok(scene) => {
                print!("{}", scene.to_toml());
                ExitCode::SUCCESS
            }
            Err(message) => {
                eprintln!("error: {message}");
                ExitCode::from(2)
            }
        },
    }
}

/// The workspace the program was built from (for `plunge fmu`'s inputs); `PLUNGE_ROOT` overrides it,
/// else the current directory if it holds the workspace's Cargo.toml.
fn workspace_root() -> PathBuf {
    if let Ok(root) = std::env::var("PLUNGE_ROOT") {
        return PathBuf::from(root);
    }
    let here = std::env::current_dir().unwrap_or_default();
    if here.join("fmu").join("Cargo.toml").exists() {
        return here;
    }
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(PathBuf::from)
        .unwrap_or(here)
}
