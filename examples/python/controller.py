#!/usr/bin/env python3
"""A PID-controlled cylinder lowered into the basin through the plunge FMU and held while the water sloshes.

The cylinder (r = 0.055 m, density 500: m = 4.75 kg/m) hangs on an actuator. A PID controller sampled at
each communication step sets the actuator force from the error between a reference depth and the
measured position (gravity fed forward, the integral term takes up buoyancy); the body's motion under
actuator + gravity + the FMU's force is integrated here and prescribed to the FMU (coupling scheme as in
free_fall.py, added-mass by default). A second PD loop holds x. The reference lowers the centre from
5 mm above the water to --depth under it along a smooth cosine ramp, off the basin's centre line so that
the antisymmetric sloshing mode is excited, then holds it.

    .venv/bin/python examples/python/controller.py
    .venv/bin/python examples/python/controller.py --dx 0.02 --t-end 1.5 --scheme implicit

Writes OUT/controller.csv, OUT/controller.png (depth, forces, wall loads, run-up) and OUT/summary.json;
OUT defaults to out/examples/controller_dx<dx>.
"""

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))  # the package from the checkout (or an installed wheel)
from plunge import GRAVITY, SCHEMES, FreeFallCase, energy_drift, fmu_path, pyplot, run_free_fall, write_csv  # noqa: E402

RADIUS, SURFACE = 0.055, 0.3


class Reference:
    """Centre height: y0 until t0, a cosine ramp to y1 over `duration`, then y1."""

    def __init__(self, y0, y1, t0, duration):
        self.y0, self.y1, self.t0, self.duration = y0, y1, t0, duration

    def __call__(self, t):
        s = min(max((t - self.t0) / self.duration, 0.0), 1.0)
        y = self.y0 + (self.y1 - self.y0) * 0.5 * (1 - math.cos(math.pi * s))
        inside = 0.0 < s < 1.0
        v = (self.y1 - self.y0) * 0.5 * math.pi / self.duration * math.sin(math.pi * s) if inside else 0.0
        return y, v


class PID:
    """u = m g + Kp e + Ki ∫e + Kd ė in y and Kp e + Kd ė in x, sampled once per communication step."""

    def __init__(self, mass, reference, x_target, kp, ki, kd, h):
        self.mass, self.reference, self.x_target = mass, reference, x_target
        self.kp, self.ki, self.kd, self.h = kp, ki, kd, h
        self.integral = 0.0
        self.last_t = None

    def __call__(self, t, p, v):
        y_ref, v_ref = self.reference(t)
        e, de = y_ref - p[1], v_ref - v[1]
        if self.last_t is None or t > self.last_t + 1e-12:  # implicit iterations repeat t: integrate once
            self.integral += e * self.h
            self.last_t = t
        fy = self.mass * GRAVITY + self.kp * e + self.ki * self.integral + self.kd * de
        fx = self.kp * (self.x_target - p[0]) - self.kd * v[0]
        return fx, fy


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scheme", choices=SCHEMES, default="added-mass")
    ap.add_argument("--density", type=float, default=500.0)
    ap.add_argument("--x", type=float, default=0.35, help="horizontal position of the centre, m (0.35)")
    ap.add_argument("--depth", type=float, default=0.1, help="target depth of the centre under the still water, m")
    ap.add_argument("--lower-time", type=float, default=0.4, help="duration of the lowering ramp, s (0.4)")
    ap.add_argument("--t-end", type=float, default=2.5, help="s (2.5)")
    ap.add_argument("--dx", type=float, default=0.01)
    ap.add_argument("--step", type=float, default=0.001)
    ap.add_argument("--bandwidth", type=float, default=3.0, help="closed-loop frequency, Hz (3)")
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--fmu")
    ap.add_argument("--out", type=Path)
    args = ap.parse_args(argv)
    out = args.out or ROOT / "out" / "examples" / f"controller_dx{args.dx:g}"
    out.mkdir(parents=True, exist_ok=True)

    y_start = SURFACE + RADIUS + 0.005
    y_target = SURFACE - args.depth
    case = FreeFallCase(scheme=args.scheme, density=args.density, start=(args.x, y_start), velocity=(0.0, 0.0),
                        dx=args.dx, h=args.step, t_end=args.t_end, threads=args.threads)
    # Gains for a critically damped loop at the bandwidth, with the body's mass plus the added mass of a
    # submerged circle (ρπr²), and the integral at a quarter of the bandwidth.
    m_eff = case.mass + 1000.0 * math.pi * RADIUS**2
    w = 2 * math.pi * args.bandwidth
    kp, kd, ki = m_eff * w * w, 2 * m_eff * w, m_eff * w * w * w / 4
    reference = Reference(y_start, y_target, 0.05, args.lower_time)
    pid = PID(case.mass, reference, args.x, kp, ki, kd, args.step)

    def progress(n, total):
        if n % 100 == 0 or n == total:
            print(f"\r  step {n}/{total}", end="", flush=True)

    print(f"PID lowering to {args.depth:g} m under the surface at x = {args.x:g} m, dx = {args.dx:g} m, "
          f"h = {args.step:g} s, scheme {args.scheme}; Kp = {kp:.0f} N/m², Ki = {ki:.0f} N/(m² s), Kd = {kd:.0f} N s/m²")
    result = run_free_fall(case, fmu_path(args.fmu), progress=progress, external=pid)
    print()
    cols = dict(result.columns)
    cols["y_reference"] = np.array([reference(t)[0] for t in cols["t"]])
    write_csv(out / "controller.csv", cols,
              f"PID lowering, scheme {args.scheme}, dx {args.dx:g} m, h {args.step:g} s; {result.stop_reason}")
    hold = cols["t"] >= 0.05 + args.lower_time + 0.3
    err = (cols["y"] - cols["y_reference"])[hold]
    summary = {
        "scheme": args.scheme, "dx": args.dx, "step": args.step, "stop_reason": result.stop_reason,
        "wall_time_s": round(result.wall_time, 1), "gains": {"kp": kp, "ki": ki, "kd": kd},
        "hold_error_max_m": float(np.abs(err).max()) if err.size else None,
        "hold_error_rms_m": float(np.sqrt(np.mean(err**2))) if err.size else None,
        "actuator_force_hold_mean": float(cols["external_y"][hold].mean()) if hold.any() else None,
        "weight_minus_buoyancy": case.mass * GRAVITY - 1000.0 * GRAVITY * math.pi * RADIUS**2,
        "wall_left_force_range": [float(cols["wall_left_force"][hold].min()), float(cols["wall_left_force"][hold].max())] if hold.any() else None,
        "wall_right_force_range": [float(cols["wall_right_force"][hold].min()), float(cols["wall_right_force"][hold].max())] if hold.any() else None,
        "runup_left_range": [float(cols["runup_left"][hold].min()), float(cols["runup_left"][hold].max())] if hold.any() else None,
        "energy_drift": energy_drift(result),
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    for k, v in summary.items():
        print(f"  {k}: {v}")
    plot(cols, args, result.stop_reason, out / "controller.png")
    print(f"wrote {out}")
    return 0 if result.completed else 1


def plot(cols, args, stop, path):
    plt = pyplot()
    if plt is None:
        print("  (matplotlib not installed: no PNG)")
        return
    t = cols["t"]
    fig, ax = plt.subplots(4, 1, figsize=(9, 11), sharex=True)
    ax[0].plot(t, SURFACE - cols["y"], label="centre depth")
    ax[0].plot(t, SURFACE - cols["y_reference"], "--", label="reference")
    ax[0].set_ylabel("depth under still water [m]")
    ax[0].legend()
    ax[0].set_title(f"PID lowering and hold, x = {args.x:g} m, dx = {args.dx:g} m, h = {args.step:g} s, "
                    f"{args.scheme}: {stop}", fontsize=9)
    ax[1].plot(t, cols["force_y"], label="fluid force_mean.y")
    ax[1].plot(t, cols["external_y"], label="actuator force (y)")
    ax[1].axhline(1000 * GRAVITY * math.pi * RADIUS**2, color="gray", ls=":", label="buoyancy ρgπr²")
    ax[1].set_ylabel("[N/m]")
    ax[1].legend()
    ax[2].plot(t, cols["wall_left_force"], label="left wall")
    ax[2].plot(t, cols["wall_right_force"], label="right wall")
    ax[2].axhline(0.5 * 1000 * GRAVITY * SURFACE**2, color="gray", ls=":", label="ρgd²/2 (still, d = 0.3 m)")
    ax[2].set_ylabel("wall load [N/m]")
    ax[2].legend()
    ax[3].plot(t, cols["runup_left"], label="left wall")
    ax[3].plot(t, cols["runup_right"], label="right wall")
    ax[3].set_ylabel("run-up [m]")
    ax[3].set_xlabel("t [s]")
    ax[3].legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
