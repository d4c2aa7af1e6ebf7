#!/usr/bin/env python3
"""Period-by-period analysis of a driven cylinder's force and the fluid's energy (scenes/driven_cylinder.toml).

    python3 scripts/driven_cylinder.py RUN_DIR [--axis x|y] [--frequency 3] [--radius 0.055]

Reads RUN_DIR/timeseries.csv (a `plunge run` of a scene with `body.oscillation_*` and, for the energy
columns, `probes.energy_budget = true`). For every full period it fits the force along the forcing axis as
F = −Ca ρ π r² a + B v + c (least squares over the period's rows) and prints Ca, B, c and the unexplained
fraction std(F − fit) / std(F). Then the energy: the fluid's mechanical energy change E(t) − E(0) against the
work the body did on it (work_body), and the work of each pass of the step at the end. Prints a markdown
table; exits 1 if a period after the first leaves more than --max-unexplained (default 0.05) unexplained.
"""
import argparse
import csv
import math
import sys
from pathlib import Path

import numpy as np


def read(run_dir):
    with open(Path(run_dir) / "timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def fit_periods(ts, axis, frequency, radius, density=1000.0):
    t = ts["t"]
    force = ts[f"force_{axis}"]
    v = ts[f"body_v{axis}"]
    a = ts[f"body_a{axis}"]
    period = 1.0 / frequency
    reference_mass = density * math.pi * radius**2
    out = []
    k = 0
    while (k + 1) * period <= t[-1] + 1e-9:
        sel = (t >= k * period - 1e-9) & (t <= (k + 1) * period + 1e-9)
        if sel.sum() < 10:
            break
        m = np.column_stack([-reference_mass * a[sel], v[sel], np.ones(sel.sum())])
        coef, *_ = np.linalg.lstsq(m, force[sel], rcond=None)
        residual = force[sel] - m @ coef
        spread = np.std(force[sel])
        out.append({"period": k + 1, "Ca": coef[0], "B": coef[1], "c": coef[2],
                    "unexplained": np.std(residual) / spread if spread > 0 else math.nan,
                    "force_std": spread})
        k += 1
    return out


def energy(ts):
    if "work_body" not in ts:
        return None
    e = ts["kinetic_energy"] + ts["potential_energy"]
    change = e - e[0]
    excess = change - ts["work_body"]
    passes = {k: ts[k][-1] for k in ts if k.startswith("work_")}
    return {"change": change, "excess": excess, "passes": passes, "t": ts["t"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--axis", default="x", choices=["x", "y"])
    ap.add_argument("--frequency", type=float, default=3.0)
    ap.add_argument("--radius", type=float, default=0.055)
    ap.add_argument("--max-unexplained", type=float, default=0.05)
    args = ap.parse_args()
    ts = read(args.run_dir)
    periods = fit_periods(ts, args.axis, args.frequency, args.radius)
    print(f"## {args.run_dir}: force along {args.axis}, F = −Ca ρπr² a + B v + c per period\n")
    print("period | Ca | B [N·s/m²] | c [N/m] | std F [N/m] | unexplained")
    print("---: | ---: | ---: | ---: | ---: | ---:")
    for p in periods:
        print(f"{p['period']} | {p['Ca']:.3f} | {p['B']:.2f} | {p['c']:.2f} | {p['force_std']:.2f} | "
              f"{p['unexplained']:.3f}")
    en = energy(ts)
    if en:
        worst = int(np.argmax(en["excess"]))
        print(f"\nfluid energy change − body work: max {en['excess'][worst]:+.4f} J/m at t = {en['t'][worst]:.3f} s; "
              f"at the end {en['excess'][-1]:+.4f} J/m (energy change {en['change'][-1]:+.4f}, body work "
              f"{en['passes'].get('work_body', math.nan):+.4f})\n")
        print("pass | work on the fluid at the end [J/m]")
        print("--- | ---:")
        for k, v in en["passes"].items():
            print(f"{k[5:]} | {v:+.5f}")
    bad = [p for p in periods[1:] if not p["unexplained"] <= args.max_unexplained]
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
