#!/usr/bin/env python3
"""Forced motion through the plunge FMU at constant speed: water entry and water exit.

Entry: the cylinder (D = 0.11 m) starts with its bottom 2 mm above the still water and moves down at V;
the slamming coefficient Cs = F/(½ρV²D) is drawn against the penetration s/D beside von Kármán (π) and
Wagner (2π), the values at first contact, and the Campbell & Weynberg (1980) fit
Cs = 5.15 [D/(D + 19 s) + 0.107 s/D]. F is the FMU's force_mean.y (impulse over the step / h), buoyancy
included.

Exit: the cylinder starts at rest with its centre 0.15 m under the still water, accelerates uniformly to
V_exit within --ramp seconds (an impulsive start would put the whole added-mass impulse in one step) and
is pulled up through the surface at constant speed until its bottom is 5 cm above the still water. The
force is drawn against time beside the quasi-static buoyancy ρ g A(y) of the part below the still level.

    .venv/bin/python examples/python/constant_speed.py
    .venv/bin/python examples/python/constant_speed.py --speed 2 --speed 5 --exit-speed 0.5 --dx 0.01

Writes OUT/entry_V<speed>.csv, OUT/exit_V<speed>.csv, OUT/constant_speed.png and OUT/summary.json
(OUT defaults to out/examples/constant_speed_dx<dx>).
"""

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))  # the package from the checkout (or an installed wheel)
from plunge import GRAVITY, WATER_DENSITY, fmu_path, forced_motion, pyplot, write_csv  # noqa: E402

RADIUS, DEPTH = 0.055, 0.3
D = 2 * RADIUS
OUTPUTS = ["force_mean.y", "force.y", "force_mean.x", "penetration", "added_mass", "wall.left.force",
           "wall.right.force"]


def campbell_weynberg(s_over_d):
    """Cs = 5.15 [D/(D + 19 s) + 0.107 s/D] (Campbell & Weynberg 1980)."""
    s_over_d = np.asarray(s_over_d, dtype=float)
    return 5.15 * (1.0 / (1.0 + 19.0 * s_over_d) + 0.107 * s_over_d)


def submerged_area(centre_y, radius=RADIUS, level=DEPTH):
    """Area of the circle below the horizontal line y = level."""
    d = centre_y - level  # centre above the level
    if d >= radius:
        return 0.0
    if d <= -radius:
        return math.pi * radius**2
    # The segment beyond a chord at signed distance d from the centre.
    return radius**2 * math.acos(d / radius) - d * math.sqrt(radius**2 - d * d)


def run(fmu_path, dx, h, threads, trajectory, t_end):
    """Drives the FMU along trajectory(t) -> (y, vy, ay) over [0, t_end]; returns the columns, the stop
    reason and the wall time (plunge.forced_motion)."""
    result = forced_motion(trajectory, t_end, dx, h, threads=threads, fmu=fmu_path, outputs=OUTPUTS)
    return result.columns, result.stop_reason, result.wall_time


def entry(fmu_path, speed, dx, h, threads, gap=0.002, depth_over_d=1.0):
    y0 = DEPTH + RADIUS + gap

    def trajectory(t):
        return y0 - speed * t, -speed, 0.0

    t_end = (gap + depth_over_d * D) / speed
    cols, stop, wall = run(fmu_path, dx, h, threads, trajectory, t_end)
    s = cols["penetration"]
    cols["s_over_d"] = s / D
    cols["cs"] = cols["force_mean_y"] / (0.5 * WATER_DENSITY * speed**2 * D)
    cols["cs_campbell_weynberg"] = np.where(s > 0, campbell_weynberg(np.maximum(s, 0) / D), np.nan)
    return cols, stop, wall


def water_exit(fmu_path, speed, dx, h, threads, start_depth=0.15, ramp=0.02, clear=0.05):
    y0 = DEPTH - start_depth
    a = speed / ramp if ramp > 0 else 0.0

    def trajectory(t):
        if t < ramp:
            return y0 + 0.5 * a * t * t, a * t, a
        return y0 + 0.5 * a * ramp**2 + speed * (t - ramp), speed, 0.0

    distance = (DEPTH + RADIUS + clear) - y0
    t_end = ramp + (distance - 0.5 * a * ramp**2) / speed
    cols, stop, wall = run(fmu_path, dx, h, threads, trajectory, t_end)
    cols["buoyancy_quasi_static"] = np.array([WATER_DENSITY * GRAVITY * submerged_area(y) for y in cols["y"]])
    return cols, stop, wall


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--speed", type=float, action="append", help="entry speed, m/s (repeatable; default 3)")
    ap.add_argument("--exit-speed", type=float, default=1.0, help="exit speed, m/s (default 1)")
    ap.add_argument("--dx", type=float, default=0.005, help="particle spacing, m (default 0.005)")
    ap.add_argument("--step", type=float, default=0.0005, help="communication step, s (default 0.0005)")
    ap.add_argument("--ramp", type=float, default=0.02, help="exit: time to reach the exit speed, s (0.02)")
    ap.add_argument("--no-exit", action="store_true")
    ap.add_argument("--no-entry", action="store_true")
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--fmu")
    ap.add_argument("--out", type=Path)
    args = ap.parse_args(argv)
    speeds = [] if args.no_entry else (args.speed or [3.0])
    fmu = fmu_path(args.fmu)
    out = args.out or ROOT / "out" / "examples" / f"constant_speed_dx{args.dx:g}"
    out.mkdir(parents=True, exist_ok=True)
    summary = {"dx": args.dx, "step": args.step, "entry": [], "exit": None}
    entries = []
    ok = True
    for v in speeds:
        print(f"entry at {v:g} m/s, dx = {args.dx:g} m, h = {args.step:g} s ...", flush=True)
        cols, stop, wall = entry(fmu, v, args.dx, args.step, args.threads)
        write_csv(out / f"entry_V{v:g}.csv", cols, f"constant-speed entry at {v:g} m/s, dx {args.dx:g} m; {stop}")
        entries.append((v, cols))
        wet = cols["s_over_d"] > 0
        early = wet & (cols["s_over_d"] <= 0.05)
        item = {"speed": v, "stop": stop, "wall_time_s": round(wall, 1),
                "cs_max": float(np.nanmax(cols["cs"])) if cols["cs"].size else float("nan"),
                "s_over_d_at_cs_max": float(cols["s_over_d"][int(np.nanargmax(cols["cs"]))]) if cols["cs"].size else None}
        for q in (0.1, 0.2, 0.3, 0.5):
            if cols["s_over_d"].size and cols["s_over_d"].max() >= q:
                item[f"cs_at_s/D={q}"] = float(np.interp(q, cols["s_over_d"], cols["cs"]))
                item[f"cs_campbell_weynberg_at_s/D={q}"] = float(campbell_weynberg(q))
        if early.any():
            item["cs_mean_s/D<=0.05"] = float(cols["cs"][early].mean())
        summary["entry"].append(item)
        ok &= stop == "completed"
        print("  ", json.dumps(item))
    exit_cols = None
    if not args.no_exit:
        print(f"exit at {args.exit_speed:g} m/s, dx = {args.dx:g} m ...", flush=True)
        exit_cols, stop, wall = water_exit(fmu, args.exit_speed, args.dx, max(args.step, 0.001), args.threads,
                                           ramp=args.ramp)
        write_csv(out / f"exit_V{args.exit_speed:g}.csv", exit_cols,
                  f"water exit at {args.exit_speed:g} m/s, dx {args.dx:g} m; {stop}")
        after = exit_cols["t"] > args.ramp + 0.02
        submerged = after & (exit_cols["y"] < DEPTH - RADIUS - 0.01)
        summary["exit"] = {
            "speed": args.exit_speed, "stop": stop, "wall_time_s": round(wall, 1),
            "force_mean_while_submerged": float(exit_cols["force_mean_y"][submerged].mean()) if submerged.any() else None,
            "buoyancy": WATER_DENSITY * GRAVITY * math.pi * RADIUS**2,
            "force_min_after_ramp": float(exit_cols["force_mean_y"][after].min()) if after.any() else None,
            "force_final": float(exit_cols["force_mean_y"][-1]) if exit_cols["t"].size else None,
        }
        ok &= stop == "completed"
        print("  ", json.dumps(summary["exit"]))
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    plot(entries, exit_cols, args, out / "constant_speed.png")
    print(f"wrote {out}")
    return 0 if ok else 1


def plot(entries, exit_cols, args, path):
    plt = pyplot()
    if plt is None:
        print("  (matplotlib not installed: no PNG)")
        return
    fig, ax = plt.subplots(1, 2 if exit_cols is not None else 1, figsize=(13, 5), squeeze=False)
    a = ax[0][0]
    for v, cols in entries:
        wet = cols["s_over_d"] > -0.01
        a.plot(cols["s_over_d"][wet], cols["cs"][wet], label=f"plunge, V = {v:g} m/s")
    s = np.linspace(0, 1, 200)
    a.plot(s, campbell_weynberg(s), "k--", label="Campbell & Weynberg 1980")
    a.axhline(math.pi, color="gray", ls=":", label="von Kármán π")
    a.axhline(2 * math.pi, color="gray", ls="-.", label="Wagner 2π")
    a.set_xlabel("s/D")
    a.set_ylabel("Cs = F / (½ρV²D)")
    a.set_xlim(-0.02, 1.0)
    a.set_ylim(bottom=min(0, a.get_ylim()[0]))
    a.set_title(f"constant-speed entry, dx = {args.dx:g} m, h = {args.step:g} s", fontsize=10)
    a.legend()
    if exit_cols is not None:
        b = ax[0][1]
        b.plot(exit_cols["t"], exit_cols["force_mean_y"], label="plunge force_mean.y")
        b.plot(exit_cols["t"], exit_cols["buoyancy_quasi_static"], "k--", label="quasi-static buoyancy ρgA(y)")
        b.set_xlabel("t [s]")
        b.set_ylabel("vertical force [N/m]")
        b2 = b.twinx()
        b2.plot(exit_cols["t"], exit_cols["y"] - RADIUS - DEPTH, color="gray", alpha=0.4)
        b2.set_ylabel("bottom above still water [m]", color="gray")
        b.set_title(f"water exit at {args.exit_speed:g} m/s (ramp {args.ramp:g} s), dx = {args.dx:g} m", fontsize=10)
        b.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
