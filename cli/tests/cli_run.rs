//! The `plunge` program end to end: outputs, determinism across thread counts, and bad scenes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn plunge() -> Command {
    Command::new(env!("CARGO_BIN_EXE_plunge"))
}

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("plunge-cli-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn run_scene(scene: &str, out: &Path, extra: &[&str], threads: &str) -> Output {
    plunge()
        .arg("run")
        .arg(workspace().join(scene))
        .arg("--out")
        .arg(out)
        .args(extra)
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .unwrap()
}

#[test]
fn timeseries_bytes_are_identical_for_one_and_two_threads() {
    for (scene, sets) in [
        (
            "scenes/dam_break.toml",
            vec!["--set", "numerics.dx=0.01", "--set", "run.t_end=0.15"],
        ),
        (
            "scenes/greenhow_lin_rho500.toml",
            vec![
                "--set",
                "numerics.dx=0.02",
                "--set",
                "run.t_end=0.04",
                "--set",
                "run.output_interval=0.002",
            ],
        ),
    ] {
        let mut args = sets.clone();
        args.extend(["--no-plots", "--no-snapshots"]);
        let one = scratch(&format!("det1-{}", scene.len()));
        let two = scratch(&format!("det2-{}", scene.len()));
        let a = run_scene(scene, &one, &args, "1");
        let b = run_scene(scene, &two, &args, "2");
        assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
        assert!(b.status.success(), "{}", String::from_utf8_lossy(&b.stderr));
        let ta = std::fs::read(one.join("timeseries.csv")).unwrap();
        let tb = std::fs::read(two.join("timeseries.csv")).unwrap();
        assert!(ta.len() > 200, "{scene}: timeseries too short");
        assert!(
            ta == tb,
            "{scene}: timeseries differ between 1 and 2 threads"
        );
        let s1: serde_json::Value =
            serde_json::from_slice(&std::fs::read(one.join("summary.json")).unwrap()).unwrap();
        let s2: serde_json::Value =
            serde_json::from_slice(&std::fs::read(two.join("summary.json")).unwrap()).unwrap();
        assert_eq!(s1["threads"], 1);
        assert_eq!(s2["threads"], 2);
    }
}

/// The rows of a run's timeseries.csv as text, keyed by their `t` field.
fn rows_by_time(dir: &Path) -> (usize, std::collections::BTreeMap<String, String>) {
    let text = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let rows: Vec<&str> = text.lines().skip(1).collect();
    let map = rows
        .iter()
        .map(|r| (r.split(',').next().unwrap().to_string(), r.to_string()))
        .collect();
    (rows.len(), map)
}

fn steps_of(dir: &Path) -> u64 {
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap();
    s["steps"].as_u64().unwrap()
}

#[test]
fn the_output_interval_does_not_change_the_solution_unless_steps_land_on_outputs() {
    // The solver's own steps: rows at the times two output intervals share are the same bytes, and so is
    // the step count. Landing on every output (`run.step_to_outputs`, what an FMU stepped at that interval
    // does) takes more, shorter steps.
    let scene = "scenes/greenhow_lin_rho500.toml";
    let base = [
        "--set",
        "numerics.dx=0.02",
        "--set",
        "run.t_end=0.03",
        "--no-plots",
        "--no-snapshots",
    ];
    let run = |name: &str, extra: &[&str]| {
        let dir = scratch(name);
        let mut args = base.to_vec();
        args.extend(extra);
        let out = run_scene(scene, &dir, &args, "2");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        dir
    };
    let fine = run("interval-fine", &["--set", "run.output_interval=0.0005"]);
    let coarse = run("interval-coarse", &["--set", "run.output_interval=0.003"]);
    let landing = run(
        "interval-landing",
        &[
            "--set",
            "run.output_interval=0.0005",
            "--set",
            "run.step_to_outputs=true",
        ],
    );
    let (fine_count, fine_rows) = rows_by_time(&fine);
    let (coarse_count, coarse_rows) = rows_by_time(&coarse);
    assert_eq!(fine_count, 61);
    assert_eq!(coarse_count, 11);
    assert_eq!(steps_of(&fine), steps_of(&coarse));
    let mut shared = 0;
    for (t, row) in &coarse_rows {
        if let Some(other) = fine_rows.get(t) {
            // dt and ppe_iterations are those of the step that reached the row's time, the same step.
            assert_eq!(row, other, "rows at t = {t} differ");
            shared += 1;
        }
    }
    assert!(shared >= 10, "only {shared} shared output times");
    assert!(
        steps_of(&landing) > steps_of(&fine),
        "landing on every 0.5 ms took {} steps, free stepping {}",
        steps_of(&landing),
        steps_of(&fine)
    );
}

#[test]
fn a_run_writes_timeseries_summary_snapshots_and_plots() {
    let out = scratch("outputs");
    let o = run_scene(
        "scenes/greenhow_lin_rho500.toml",
        &out,
        &[
            "--set",
            "numerics.dx=0.02",
            "--set",
            "run.t_end=0.04",
            "--set",
            "run.picture_times=[0.03]",
        ],
        "2",
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let header = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let header = header.lines().next().unwrap();
    for column in [
        "t",
        "wall_left_force",
        "wall_right_force",
        "runup_left",
        "runup_right",
        "kinetic_energy",
        "body_x",
        "body_y",
        "body_vx",
        "body_vy",
        "penetration",
        "force_x",
        "force_y",
        "torque",
    ] {
        assert!(
            header.split(',').any(|c| c == column),
            "no column {column} in {header}"
        );
    }
    assert!(header.starts_with("t,"));
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    for key in [
        "wall_time_s",
        "steps",
        "fluid_particles",
        "total_particles",
        "dx",
        "t_end",
        "ppe_iterations_mean",
    ] {
        assert!(summary.get(key).is_some(), "summary lacks {key}");
    }
    assert!(summary["metrics"]["penetration_rms_m"].as_f64().is_some());
    for file in [
        "penetration.png",
        "force.png",
        "wall_loads.png",
        "runup.png",
        "center_height.png",
        "picture_t0.030.png",
        "particles.pvd",
    ] {
        assert!(out.join(file).exists(), "missing {file}");
    }
    let vtu: Vec<_> = std::fs::read_dir(out.join("snapshots")).unwrap().collect();
    assert!(!vtu.is_empty());
    let first = std::fs::read_to_string(vtu[0].as_ref().unwrap().path()).unwrap();
    for name in ["velocity", "pressure", "kind"] {
        assert!(
            first.contains(&format!("Name=\"{name}\"")),
            "vtu lacks {name}"
        );
    }
}

/// Writes a scene file and runs it; returns (exit code, stderr).
fn run_bad(name: &str, text: &str, extra: &[&str]) -> (i32, String) {
    let dir = scratch(name);
    let path = dir.join("scene.toml");
    std::fs::write(&path, text).unwrap();
    let o = plunge()
        .arg("run")
        .arg(&path)
        .arg("--out")
        .arg(dir.join("out"))
        .args(extra)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(!stderr.contains("panicked"), "{name}: panic: {stderr}");
    (o.status.code().unwrap_or(-1), stderr)
}

#[test]
fn bad_scenes_are_refused_with_the_key_named_and_no_panic() {
    let cases: [(&str, &str, &[&str], &str); 9] = [
        ("unknown-key", "[fluid]\ndensty = 1000.0\n", &[], "densty"),
        ("unknown-section", "[bodyy]\nradius = 0.05\n", &[], "bodyy"),
        (
            "negative-dx",
            "[numerics]\ndx = -0.01\n",
            &[],
            "numerics.dx",
        ),
        (
            "too-deep",
            "[basin]\nheight = 0.2\nwater_depth = 0.3\n",
            &[],
            "basin.water_depth",
        ),
        (
            "coarse-dx",
            "[basin]\nwater_depth = 0.02\n[numerics]\ndx = 0.01\n",
            &[],
            "numerics.dx",
        ),
        ("wrong-type", "[numerics]\ndx = \"fine\"\n", &[], "dx"),
        ("not-toml", "[numerics\ndx = 0.01\n", &[], "TOML"),
        ("bad-override", "", &["--set", "numerics.dxx=0.01"], "dxx"),
        (
            "body-in-floor",
            "[body]\ncenter = [0.5, 0.02]\n",
            &[],
            "body.center",
        ),
    ];
    for (name, text, extra, key) in cases {
        let (code, stderr) = run_bad(name, text, extra);
        assert_eq!(code, 2, "{name}: exit code {code}: {stderr}");
        assert!(
            stderr.contains(key),
            "{name}: message does not name `{key}`: {stderr}"
        );
    }
}

#[test]
fn check_prints_the_scene_with_defaults_and_overrides() {
    let o = plunge()
        .args(["check", "--set", "numerics.dx=0.02"])
        .output()
        .unwrap();
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("dx = 0.02"), "{text}");
    assert!(text.contains("[body]"));
}
