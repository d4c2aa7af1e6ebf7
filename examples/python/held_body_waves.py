#!/usr/bin/env python3
"""The wave load on a cylinder held still after it was lowered: the floor under controller.py's hold.

controller.py lowers the cylinder along a cosine ramp to --depth under the surface at x = 0.35 m, off the
centre line so that the sloshing modes are excited, and a PID loop holds it there. This script prescribes
the same reference exactly (no controller, no body dynamics: `plunge.forced_motion`), so what the body
feels while held is the water's answer alone: the sloshing the lowering excited, plus numerical noise.
For each half second of the hold it prints the standard deviation of `force_mean.y` as a fraction of the
buoyancy ρgπr², split into the part slower than --split Hz (a moving mean over 1/split s: the waves) and
the rest (particle noise).

    .venv/bin/python examples/python/held_body_waves.py [--dx 0.01] [--t-end 2.5] [--scene FILE]

Writes OUT/held_body_waves.csv (t, y, force_mean_y) and OUT/summary.json; OUT defaults to
out/examples/held_body_waves_dx<dx>.
"""

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))
import plunge  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from controller import RADIUS, SURFACE, Reference  # noqa: E402


def trajectory(reference):
    """(y, vy, ay) of the reference's cosine ramp at t (the acceleration of the ramp, zero outside it)."""

    def at(t):
        y, v = reference(t)
        s = (t - reference.t0) / reference.duration
        a = 0.0
        if 0.0 < s < 1.0:
            a = (reference.y1 - reference.y0) * 0.5 * (math.pi / reference.duration) ** 2 * math.cos(math.pi * s)
        return y, v, a

    return at


def hold_windows(t, force, start, end, width, split, buoyancy):
    """Per window [a, a + width) from start to end: std of the force, and of its slow part (moving mean over
    1/split s) and fast part (the rest), each over the buoyancy."""
    h = t[1] - t[0]
    n = max(1, round(1.0 / (split * h)))
    rows = []
    a = start
    while a + width <= end + 1e-9:
        sel = (t >= a - 1e-9) & (t < a + width - 1e-9)
        f = force[sel]
        slow = np.convolve(f, np.ones(n) / n, mode="same")[n:-n]
        fast = (f[n:-n] - slow)
        rows.append({"window": [round(a, 3), round(a + width, 3)], "std": float(f.std() / buoyancy),
                     "slow_std": float(slow.std() / buoyancy), "fast_std": float(fast.std() / buoyancy),
                     "mean": float(f.mean())})
        a += width
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--x", type=float, default=0.35)
    ap.add_argument("--depth", type=float, default=0.1)
    ap.add_argument("--lower-time", type=float, default=0.4)
    ap.add_argument("--t-end", type=float, default=2.5)
    ap.add_argument("--dx", type=float, default=0.01)
    ap.add_argument("--step", type=float, default=0.001)
    ap.add_argument("--split", type=float, default=20.0, help="slow/fast split frequency, Hz (20)")
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--fmu")
    ap.add_argument("--scene", type=Path, help="a scene file for the FMU's `scene` parameter (its numerics)")
    ap.add_argument("--out", type=Path)
    args = ap.parse_args(argv)
    out = args.out or ROOT / "out" / "examples" / f"held_body_waves_dx{args.dx:g}"
    out.mkdir(parents=True, exist_ok=True)
    # The controller's reference: from 5 mm above the water to --depth under it, starting at 0.05 s.
    reference = Reference(SURFACE + RADIUS + 0.005, SURFACE - args.depth, 0.05, args.lower_time)
    parameters = {"scene": str(args.scene.resolve())} if args.scene else None
    result = plunge.forced_motion(trajectory(reference), args.t_end, args.dx, args.step, threads=args.threads,
                                  fmu=args.fmu, x=args.x, parameters=parameters)
    t, y, force = result["t"], result["y"], result["force_mean_y"]
    buoyancy = plunge.WATER_DENSITY * plunge.GRAVITY * math.pi * RADIUS**2
    hold_start = 0.05 + args.lower_time + 0.3
    first = math.ceil(2 * hold_start) / 2  # half seconds from the first one inside the hold
    windows = hold_windows(t, force, first, t[-1], 0.5, args.split, buoyancy)
    np.savetxt(out / "held_body_waves.csv", np.column_stack([t, y, force]), delimiter=",",
               header="t,y,force_mean_y", comments="")
    summary = {"stop_reason": result.stop_reason, "dx": args.dx, "step": args.step, "buoyancy": buoyancy,
               "split_hz": args.split, "windows": windows, "wall_time_s": result.wall_time}
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    print(f"{result.stop_reason}; held from {hold_start:g} s; std of force_mean.y over the buoyancy "
          f"({buoyancy:.2f} N/m): total = slower than {args.split:g} Hz (+) faster")
    for w in windows:
        print(f"  {w['window'][0]:.1f}–{w['window'][1]:.1f} s: {100 * w['std']:.2f} % = {100 * w['slow_std']:.2f} % "
              f"(+) {100 * w['fast_std']:.2f} %  (mean {w['mean']:.2f} N/m)")
    return 0 if result.stop_reason == "completed" else 1


if __name__ == "__main__":
    sys.exit(main())
