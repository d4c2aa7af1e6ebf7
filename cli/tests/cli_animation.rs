//! `animation.gif` of `plunge run`: one frame per `run.frame_interval` (and one at t_end), shown at
//! 10 frames per second, the entry visible (first and last frames differ); `--no-animation` skips it.

use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "plunge-cli-animation-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The default scene, coarse and short: dx = 20 mm up to 0.5 s (the entry is at 0.32 s).
fn run_default_scene(out: &Path, extra: &[&str]) {
    let o = Command::new(env!("CARGO_BIN_EXE_plunge"))
        .args(["run", "--out"])
        .arg(out)
        .args([
            "--no-snapshots",
            "--set",
            "numerics.dx=0.02",
            "--set",
            "run.t_end=0.5",
        ])
        .args(extra)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// (delay in hundredths of a second, RGBA pixels) of every frame.
fn frames(path: &Path) -> Vec<(u16, Vec<u8>)> {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options
        .read_info(std::fs::File::open(path).unwrap())
        .unwrap();
    let mut frames = Vec::new();
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        frames.push((frame.delay, frame.buffer.to_vec()));
    }
    frames
}

#[test]
fn the_default_scene_writes_one_frame_per_frame_interval_and_the_entry_changes_the_picture() {
    let out = scratch("default");
    // 0.5 s every 0.04 s: frames at 0, 0.04, …, 0.48 and at t_end.
    run_default_scene(&out, &["--set", "run.frame_interval=0.04"]);
    let frames = frames(&out.join("animation.gif"));
    assert_eq!(frames.len(), 14);
    assert!(frames.iter().all(|(delay, _)| *delay == 10), "10 frames/s");
    let (first, last) = (&frames[0].1, &frames[frames.len() - 1].1);
    let changed = first
        .chunks_exact(4)
        .zip(last.chunks_exact(4))
        .filter(|(a, b)| a != b)
        .count();
    assert!(
        changed > first.len() / 4 / 20,
        "only {changed} pixels differ between the first and the last frame"
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["animation_frames"], 14);
}

#[test]
fn no_animation_and_a_zero_frame_interval_write_no_gif() {
    for (name, extra) in [
        ("flag", vec!["--no-animation"]),
        ("zero", vec!["--set", "run.frame_interval=0"]),
    ] {
        let out = scratch(name);
        run_default_scene(&out, &[&extra[..], &["--set", "run.t_end=0.05"]].concat());
        assert!(!out.join("animation.gif").exists(), "{name}");
        assert!(out.join("timeseries.csv").exists());
    }
}
