#!/usr/bin/env python3
"""Figures of the long runs of issue 17 (docs/robustness.md), from the time series of `plunge run`.

    python3 scripts/long_runs.py [OUT]      OUT = out/robustness (scripts/robustness.sh long writes it)

Still tank (scripts/robustness/still_tank_60s.toml): the volume drift is read from the water's centroid
height ybar = E_pot / (M g), M = rho W H0 (a layer of uniform density has ybar = H/2, so a change of
ybar is a change of the layer's volume), and from the surface at the walls (run-up); the largest speed
of any fluid particle over the run. Floating cylinder (scripts/robustness/float_rho500_30s.toml): its
centre height against the hydrostatic equilibrium, where the submerged segment's area is
rho_b/rho_w * pi r^2 (a half disc for rho_b = 500, so the centre sits at the free surface) and the free
surface stands at H0 + (rho_b/rho_w) pi r^2 / W.
"""
import csv
import json
import math
import statistics
import sys
from pathlib import Path

RHO, G, W, H0 = 1000.0, 9.81, 1.0, 0.3
R, RHO_BODY = 0.055, 500.0


def rows(path):
    with open(path) as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def still_tank(folder):
    data = rows(folder / "timeseries.csv")
    summary = json.loads((folder / "summary.json").read_text())
    mass = RHO * W * H0
    ybar = [r["potential_energy"] / (mass * G) for r in data]
    level = [(r["runup_left"] + r["runup_right"]) / 2 for r in data]
    t = [r["t"] for r in data]
    worst = max(range(len(data)), key=lambda k: abs(ybar[k] / ybar[0] - 1))
    fastest = max(range(len(data)), key=lambda k: data[k]["max_speed"])
    print(f"still tank: t = 0 to {t[-1]:g} s, {summary['steps']} steps, {summary['wall_time_s']:.0f} s wall, "
          f"{summary['fluid_particles']} fluid particles, {summary['particles_reflected']} reflected")
    print(f"  centroid height ybar: {ybar[0]:.6f} m at t = 0, {ybar[-1]:.6f} m at the end "
          f"({100 * (ybar[-1] / ybar[0] - 1):+.3f} % of volume), largest drift "
          f"{100 * (ybar[worst] / ybar[0] - 1):+.3f} % at t = {t[worst]:g} s")
    print(f"  surface at the walls: {level[0]:.4f} m at t = 0, {level[-1]:.4f} m at the end, "
          f"range {min(level):.4f} to {max(level):.4f} m")
    print(f"  largest particle speed {data[fastest]['max_speed']:.4f} m/s at t = {t[fastest]:g} s; "
          f"{statistics.mean(r['max_speed'] for r in data if r['t'] >= t[-1] - 10):.4f} m/s mean over the last 10 s; "
          f"largest kinetic energy {max(r['kinetic_energy'] for r in data):.3e} J/m")


def floating_cylinder(folder, log):
    data = rows(folder / "timeseries.csv")
    summary = json.loads((folder / "summary.json").read_text())
    ratio = RHO_BODY / RHO
    # The water's area is its particles' (N dx^2); the cylinder displaces ratio * pi r^2 more.
    water = summary["fluid_particles"] * summary["dx"] ** 2
    level_eq = (water + ratio * math.pi * R * R) / W
    t_end = data[-1]["t"]
    print(f"floating cylinder ({folder.name}): reached t = {t_end:g} s, {summary['steps']} steps, "
          f"{summary['wall_time_s']:.0f} s wall; {summary['fluid_particles']} fluid particles; equilibrium "
          f"centre (= free surface) ({water:.6f} + {ratio} pi r^2) / W = {level_eq:.6f} m")
    if log.exists():
        for line in log.read_text().splitlines():
            if "error" in line:
                print(f"  {line.strip()}")
    for start in (5.0, 10.0, t_end - 5.0):
        window = [r for r in data if start <= r["t"] <= min(start + 5.0, t_end)]
        y = [r["body_y"] for r in window]
        x = [r["body_x"] for r in window]
        level = [(r["runup_left"] + r["runup_right"]) / 2 for r in window]
        draft = [lv - (yy - R) for lv, yy in zip(level, y)]
        # The water's waves: twice the mean kinetic energy over the window is their energy (equipartition
        # of a standing wave's kinetic and potential parts).
        waves = 2 * statistics.mean(r["kinetic_energy"] for r in window)
        print(f"  t = {window[0]['t']:.1f} to {window[-1]['t']:.1f} s: centre y mean {statistics.mean(y):.4f} m "
              f"(equilibrium {level_eq:.4f}, off by {1000 * (statistics.mean(y) - level_eq):+.1f} mm), "
              f"range {min(y):.4f} to {max(y):.4f} m, standard deviation {1000 * statistics.pstdev(y):.1f} mm; x from {x[0]:.3f} to {x[-1]:.3f} m; "
              f"draft below the wall level mean {1000 * statistics.mean(draft):.1f} mm (hydrostatic {1000 * R:.1f} mm); "
              f"wave energy 2 <E_kin> {waves:.3f} J/m")


def main():
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/robustness")
    if (out / "still_tank_60s" / "timeseries.csv").exists():
        still_tank(out / "still_tank_60s")
    for name in ("float_rho500_30s", "float_rho500_at_rest_30s"):
        if (out / name / "timeseries.csv").exists():
            floating_cylinder(out / name, out / f"{name}.log")


if __name__ == "__main__":
    main()
