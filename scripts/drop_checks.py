#!/usr/bin/env python3
"""The drop bars of issue 14, measured from `plunge run` outputs of the reference drops.

For each run directory (a `scenes/seed_rhoR.toml` run to 3 s with `--set probes.energy_budget=true`):

- energy: the largest rise of the water's and the body's mechanical energy above its initial value,
  max_t (E_fluid + E_body)(t) − (E_fluid + E_body)(0), J/m (the bar: ≤ 0.5 J/m);
- symmetry: the left and right wall loads, each a 50 ms running mean, their largest difference up to
  1.5 s relative to their mean, |L − R| / ((L + R)/2) (the bar: ≤ 5 %);
- settled: the right wall's mean load over the last second against ρ g (d + Δd)²/2, Δd = m_b / (ρ W) the
  rise of the water by the floating body's displacement (the bar: within 1 %);
- late peak: the largest wall-load sample after 2 s over the settled load (the bar: ≤ 2).

A run shorter than 3 s (an ensemble of the symmetry figure, say) gets the first two only.

Usage: scripts/drop_checks.py RUN_DIR [RUN_DIR ...]  (each with timeseries.csv and summary.json; the body's
density is read from the scene's file name in summary.json, seed_rhoR.toml); prints one line per run.
"""
import csv
import json
import math
import sys
from pathlib import Path

RHO, G, DEPTH, WIDTH, RADIUS = 1000.0, 9.81, 0.3, 1.0, 0.055


def columns(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def running_mean(t, y, window):
    out, lo, total = [], 0, 0.0
    for hi in range(len(t)):
        total += y[hi]
        while t[hi] - t[lo] > window:
            total -= y[lo]
            lo += 1
        out.append(total / (hi - lo + 1))
    return out


def check(run):
    c = columns(run / "timeseries.csv")
    summary = json.loads((run / "summary.json").read_text())
    scene = summary["scene"]
    density = float("".join(ch for ch in Path(scene).stem.split("rho")[-1] if ch.isdigit()))
    t = c["t"]
    energy = [k + p + b for k, p, b in zip(c["kinetic_energy"], c["potential_energy"], c["body_energy"])]
    rise = max(e - energy[0] for e in energy)
    left = running_mean(t, c["wall_left_force"], 0.05)
    right = running_mean(t, c["wall_right_force"], 0.05)
    asym = max(abs(l - r) / (0.5 * (l + r)) for ti, l, r in zip(t, left, right) if ti <= 1.5 and l + r > 0)
    rise_d = density * math.pi * RADIUS**2 / (RHO * WIDTH)
    expected = 0.5 * RHO * G * (DEPTH + rise_d) ** 2
    line = f"{run.name}: density {density:.0f}: energy rise {rise:+.3f} J/m; L/R (50 ms means, t ≤ 1.5 s) {100 * asym:.1f} %"
    # The settled load and the late peak need the waves to have passed: only for runs of 3 s (the bars').
    if t[-1] >= 3.0 - 1e-9:
        last = [r for ti, r in zip(t, c["wall_right_force"]) if ti >= t[-1] - 1.0]
        settled = sum(last) / len(last)
        late = max(max(l, r) for ti, l, r in zip(t, c["wall_left_force"], c["wall_right_force"]) if ti > 2.0)
        line += (f"; settled {settled:.1f} N/m against {expected:.1f} ({100 * (settled / expected - 1):+.2f} %); "
                 f"after 2 s max {late:.0f} N/m = {late / settled:.2f} × settled")
    else:
        line += f"; ends at {t[-1]:.2f} s: no settled load or late peak (they need 3 s)"
    print(line)


if __name__ == "__main__":
    for arg in sys.argv[1:]:
        check(Path(arg))
