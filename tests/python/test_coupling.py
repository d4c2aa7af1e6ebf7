"""The coupling examples (examples/python, examples/c/free_fall.c) on coarse, short runs.

dx = 0.018 m and a few hundredths of a second of water contact keep each test to seconds; the figures of
docs/stability.md come from scripts/stability_report.py at finer settings.
"""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from conftest import COARSE_DX, ROOT

from plunge import FreeFallCase, compare_penetration, energy_drift, read_csv, run_free_fall  # noqa: E402

DX = COARSE_DX  # 0.018 m = r/3, the coarsest spacing the cylinder allows
PYTHON = sys.executable


def entry_case(scheme, density, t_end=0.03, **kw):
    """Entry at the laboratory speed from 2 mm above the still water."""
    return FreeFallCase(scheme=scheme, density=density, dx=DX, start=(0.5, 0.3 + 0.055 + 0.002),
                        velocity=(0.0, -2.955), t_end=t_end, threads=1, **kw)


def test_implicit_coupling_satisfies_newtons_law_at_every_step_and_keeps_the_energy_budget(fmu_path):
    r = run_free_fall(entry_case("implicit", 500.0), fmu_path)
    assert r.completed and r.stop_reason == "completed", r.stop_reason
    assert r["penetration"][-1] > 0.03, "the cylinder went into the water"
    assert not r.nonconverged
    it = r["iterations"][1:]
    assert it.max() >= 2, "iterations happened once the cylinder was wet"
    converged = r["residual"][1:] <= r.case.rtol
    jumped = np.isin(np.round(r["t"][1:] - r.case.h, 9), np.round(r.jumps, 9))
    assert np.all(converged | jumped), r["residual"]
    assert energy_drift(r) < 1e-3, energy_drift(r)


def thrown_out(r):
    """The body was thrown back out of the water: upward faster than 1 m/s, above the surface at the end."""
    return r["vy"].max() > 1.0 and r["penetration"][-1] < 0.0


def test_explicit_coupling_of_a_light_cylinder_fails_within_a_few_steps_of_contact(fmu_path):
    """Density ratio 0.1: the added mass is many times the body's mass. The staggered scheme applies the
    impact force of a step in which the body did not slow down: the body is thrown back out of the water
    (the water leaves it, `numerics.body_separation`), or, where the water could hold on to it, the
    oscillation blows up."""
    r = run_free_fall(entry_case("explicit", 100.0), fmu_path)
    diverged = not r.completed and r.stop_reason.startswith("diverged") and r["t"][-1] < 0.02
    assert diverged or thrown_out(r), (r.stop_reason, r["vy"].max(), r["penetration"][-1])
    assert r["vy"][:5].max() > 1.0, "within a few steps of contact"


def test_added_mass_coupling_throws_a_body_of_density_ratio_0_1_out_of_the_water(fmu_path):
    """The added-mass scheme's first wet step has no estimate yet (m_a = 0), so the body does not slow
    down in it; the next prediction then overshoots upward, the water leaves the body (m_a reported 0) and
    m_a a_{n-1} with the largest m_a of the window keeps pushing it up for the window's length. At this
    ratio use the implicit scheme (docs/stability.md)."""
    r = run_free_fall(entry_case("added-mass", 100.0), fmu_path)
    assert r.completed, r.stop_reason
    assert thrown_out(r), (r["vy"].max(), r["penetration"][-1])


@pytest.mark.parametrize("scheme, density", [("added-mass", 250.0), ("implicit", 100.0)])
def test_added_mass_and_implicit_coupling_keep_a_light_body_in_the_water(fmu_path, scheme, density):
    r = run_free_fall(entry_case(scheme, density), fmu_path)
    assert r.completed, r.stop_reason
    speed = np.hypot(r["vx"], r["vy"])
    assert speed.max() <= 3.0, "no faster than the entry (2.955 m/s, plus 2 mm of free fall)"
    assert r["penetration"][-1] > 0.0
    assert r["vy"].max() < 0.0, "never thrown upward"


def test_implicit_coupling_of_a_light_cylinder_with_the_seed_scheme_stays_in_the_water(fmu_path, tmp_path):
    """Density ratio 0.1 with the seed's scheme, where the water never leaves the body
    (`numerics.body_separation = false`, `numerics.dry_body_atmosphere = false`, a scene file given as the
    FMU's `scene` parameter): the implicit scheme keeps the body in the water there as well."""
    text = (ROOT / "scenes" / "seed_rho500.toml").read_text()
    assert "[numerics]\n" in text
    scene = tmp_path / "attached.toml"
    scene.write_text(text.replace("[numerics]\n", "[numerics]\nbody_separation = false\n"
                                  "dry_body_atmosphere = false\n"))
    r = run_free_fall(entry_case("implicit", 100.0, parameters={"scene": str(scene)}), fmu_path)
    assert r.completed, r.stop_reason
    speed = np.hypot(r["vx"], r["vy"])
    print(f"largest speed {speed.max():.3f} m/s, penetration at the end {r['penetration'][-1]:.4f} m")
    assert speed.max() <= 3.0, "no faster than the entry (2.955 m/s, plus 2 mm of free fall)"
    assert r["penetration"][-1] > 0.0, "the body stays in the water"
    assert r["vy"][-1] < 0.0, "and still sinks, braked"


def test_explicit_coupling_of_a_heavy_cylinder_is_stable_and_agrees_with_implicit(fmu_path):
    explicit = run_free_fall(entry_case("explicit", 3000.0), fmu_path)
    implicit = run_free_fall(entry_case("implicit", 3000.0), fmu_path)
    assert explicit.completed and implicit.completed
    gap = np.abs(explicit["penetration"] - implicit["penetration"]).max()
    assert gap < 1e-3, gap


def test_coupled_free_fall_from_release_follows_the_monolithic_run(fmu_path, tmp_path):
    """The reference drop from rest at (0.5, 0.855) m, implicit coupling against `plunge run` (free body),
    both at dx = 0.018 m, to 0.06 s after contact: penetration within 3 mm."""
    from plunge import monolithic_run

    case = FreeFallCase(scheme="implicit", density=500.0, dx=DX, t_end=0.38, threads=1)
    coupled = run_free_fall(case, fmu_path)
    assert coupled.completed
    mono = monolithic_run(500.0, DX, 0.38, tmp_path / "mono", threads=1)
    cmp = compare_penetration(coupled, mono, 0.319, 0.06)
    assert cmp["until"] == pytest.approx(0.379, abs=1e-9)
    assert coupled["penetration"][-1] > 0.08
    print(f"dx = {DX} m: max |penetration difference| {1000 * cmp['max_abs']:.2f} mm up to t = {cmp['until']} s")
    assert cmp["max_abs"] < 3e-3, cmp["max_abs"]


def run_example(args, tmp_path, fmu_path, timeout=120):
    run = subprocess.run([PYTHON, *args, "--fmu", str(fmu_path), "--out", str(tmp_path), "--threads", "1"],
                         capture_output=True, text=True, timeout=timeout, cwd=ROOT)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    return run


def test_free_fall_example_writes_csv_png_and_summary(fmu_path, tmp_path):
    run_example([str(ROOT / "examples/python/free_fall.py"), "--scheme", "added-mass", "--dx", str(DX),
                 "--t-end", "0.34", "--window", "0.02"], tmp_path, fmu_path)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["scheme"] == "added-mass" and summary["completed"]
    assert summary["penetration_compared_until_s"] == pytest.approx(0.339)
    data = read_csv(tmp_path / "free_fall.csv")
    assert len(data["t"]) == 341 and data["t"][-1] == pytest.approx(0.34)
    # Free fall in air before contact: y = 0.855 - g t²/2 exactly (constant acceleration per step).
    dry = data["t"] < 0.3
    assert np.allclose(data["y"][dry], 0.855 - 0.5 * 9.81 * data["t"][dry] ** 2, atol=1e-12)
    assert (tmp_path / "free_fall.png").stat().st_size > 10_000
    assert (tmp_path / "penetration_comparison.csv").is_file()


def test_controller_example_lowers_the_cylinder_to_the_target_depth(fmu_path, tmp_path):
    run_example([str(ROOT / "examples/python/controller.py"), "--dx", str(DX), "--t-end", "0.4",
                 "--lower-time", "0.15", "--depth", "0.1"], tmp_path, fmu_path)
    data = read_csv(tmp_path / "controller.csv")
    assert data["t"][-1] == pytest.approx(0.4)
    assert abs((0.3 - data["y"][-1]) - 0.1) < 0.02, data["y"][-1]
    assert data["wall_left_force"].max() > 0 and data["wall_right_force"].max() > 0
    assert (tmp_path / "controller.png").stat().st_size > 10_000


def test_constant_speed_example_entry_and_exit(fmu_path, tmp_path):
    run_example([str(ROOT / "examples/python/constant_speed.py"), "--dx", str(DX), "--speed", "3",
                 "--no-exit", "--step", "0.001"], tmp_path, fmu_path)
    summary = json.loads((tmp_path / "summary.json").read_text())
    entry = summary["entry"][0]
    assert entry["stop"] == "completed"
    for q in ("0.2", "0.3"):  # measured 1.25 and 1.05 against 1.18 and 0.93 at dx = 0.018 m
        ratio = entry[f"cs_at_s/D={q}"] / entry[f"cs_campbell_weynberg_at_s/D={q}"]
        assert 0.5 < ratio < 1.5, (q, entry)
    # The exit at dx = 0.01 m: at 0.018 m (r/dx = 3) the water closing the wake under the rising body
    # meets the repulsion between close fluid pairs (the default `free_surface.repulsion_pairs = "all"`)
    # and the mean force while submerged is −200 N/m (drag coefficient about 2.6; +17.7 N/m with the seed's
    # surface-pair repulsion). At 0.01 m the default gives −18 N/m (plunge run, impulsive start, Cd ≈ 1.0).
    exit_dir = tmp_path / "exit"
    run_example([str(ROOT / "examples/python/constant_speed.py"), "--dx", "0.01", "--no-entry",
                 "--exit-speed", "1.5", "--step", "0.001"], exit_dir, fmu_path)
    summary = json.loads((exit_dir / "summary.json").read_text())
    exit_ = summary["exit"]
    assert exit_["stop"] == "completed"
    buoyancy = 1000 * 9.81 * math.pi * 0.055**2
    # Pulled up at 1.5 m/s, drag opposes the motion: below buoyancy while submerged.
    assert -buoyancy < exit_["force_mean_while_submerged"] < buoyancy, exit_
    cols = read_csv(exit_dir / "exit_V1.5.csv")
    assert cols["buoyancy_quasi_static"][0] == pytest.approx(buoyancy)
    assert cols["buoyancy_quasi_static"][-1] == 0.0
    assert (tmp_path / "constant_speed.png").stat().st_size > 10_000


def test_c_free_fall_example_computes_what_the_python_master_computes(unzipped, model_description, fmu_path, tmp_path):
    exe = tmp_path / "free_fall"
    library = unzipped / "binaries" / "linux64" / "plunge.so"
    build = subprocess.run(["bash", str(ROOT / "examples/c/free_fall_build.sh"), str(exe)],
                           env={"PATH": "/usr/bin:/bin", "PYTHON": PYTHON, "PLUNGE_LIBRARY": str(library)},
                           capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    run = subprocess.run([str(exe), str(unzipped / "resources"), model_description.guid, "implicit", "500",
                          str(DX), "0.02", "0.001", "0.357", "-2.955"], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stdout + run.stderr
    lines = run.stdout.splitlines()
    assert lines[-1].startswith("completed at t = 0.0200 s"), lines[-1]
    rows = [list(map(float, line.split())) for line in lines[2:-1]]
    assert [r[0] for r in rows] == [0.01, 0.02]
    python = run_free_fall(entry_case("implicit", 500.0, t_end=0.02), fmu_path)
    assert rows[-1][1] == pytest.approx(python["y"][-1], abs=1e-5)
    assert rows[-1][4] == pytest.approx(python["force_y"][-1], rel=1e-3, abs=1e-2)
