#!/usr/bin/env python3
"""The driven cylinder's force at twice the forcing frequency: how much of the "unexplained" part is physics.

    .venv/bin/python scripts/driven_second_harmonic.py RUN_DIR --axis y --frequency 3 [--amplitude 0.01]
        [--center 0.5 0.15]

Why. Issue 14 measures a driven cylinder's force against the linear fit F = −Ca ρπr² a + B v + c per
period (scripts/driven_cylinder.py) and calls what the fit leaves "unexplained". At 1 cm amplitude the
added mass itself changes along a vertical stroke (the free surface is 9.5 cm above the cylinder's top,
the floor 9.5 cm below its bottom), and a body whose added mass depends on its position feels a force at
twice the forcing frequency that no choice of Ca, B and c can fit.

Derivation. In potential flow the water's kinetic energy is T = ½ m_a(y) ẏ² for a body moving along y,
and Lagrange's equation for the body gives the hydrodynamic force F = −d/dt(m_a ẏ) + ½ m_a' ẏ² =
−m_a ÿ − ½ m_a' ẏ² (m_a' = dm_a/dy). With y = y₀ + A sin ωt and m_a(y) ≈ m₀ + m_a' (y − y₀):
    F = m₀ A ω² sin ωt + ¼ m_a' A² ω² − ¾ m_a' A² ω² cos 2ωt + O(A³),
a mean ¼ m_a' A² ω² (taken up by c) and a second harmonic of amplitude ¾ |m_a'| A² ω², in phase with
cos 2ωt when m_a' < 0 (the added mass falls toward the free surface). Along x at the centre of the
symmetric basin m_a'(x) = 0: no second harmonic at this order. m_a' comes from the boundary-element
added mass of scripts/potential_flow_added_mass.py at y₀ ± A with the linearised free surface at the
forcing frequency (the high-frequency limit φ = 0 is printed beside it). The free surface's own
second-order waves are left out: at 2ω they decay as exp(−(2ω)²/g · depth), under 1e-8 at 3 Hz.

For every period after the first it prints the linear fit's unexplained fraction, the fitted second
harmonic (F − fit ≈ C cos 2ωt + S sin 2ωt) as a fraction of the force's standard deviation, and the
unexplained fraction of the fit with the second harmonic added; then the mean C, S over the periods
against the potential-flow amplitude ¾ |m_a'| A² ω².
"""
import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import potential_flow_added_mass as pfam  # noqa: E402
from driven_cylinder import read  # noqa: E402  RUN_DIR/timeseries.csv as arrays by column

RHO, G = 1000.0, 9.81


def periods(ts, axis, frequency, radius):
    """Per period after the first: (period, unexplained by the linear fit, second harmonic's std over
    the force's, unexplained with the second harmonic in the fit, C, S)."""
    t, force = ts["t"], ts[f"force_{axis}"]
    v, a = ts[f"body_v{axis}"], ts[f"body_a{axis}"]
    mass = RHO * math.pi * radius**2
    w2 = 2 * (2 * math.pi * frequency)
    out = []
    k = 1
    while (k + 1) / frequency <= t[-1] + 1e-9:
        sel = (t >= k / frequency - 1e-9) & (t <= (k + 1) / frequency + 1e-9)
        linear = np.column_stack([-mass * a[sel], v[sel], np.ones(sel.sum())])
        harmonic = np.column_stack([np.cos(w2 * t[sel]), np.sin(w2 * t[sel])])
        spread = np.std(force[sel])
        coef, *_ = np.linalg.lstsq(linear, force[sel], rcond=None)
        residual = force[sel] - linear @ coef
        both = np.column_stack([linear, harmonic])
        coef2, *_ = np.linalg.lstsq(both, force[sel], rcond=None)
        residual2 = force[sel] - both @ coef2
        c, s = coef2[3], coef2[4]
        out.append((k + 1, np.std(residual) / spread, math.hypot(c, s) / math.sqrt(2) / spread,
                    np.std(residual2) / spread, c, s))
        k += 1
    return out


def potential_flow_amplitude(axis, frequency, amplitude, center, radius, panels=2.5e-3, body_panels=256):
    """Per surface condition (the linearised free surface at the forcing frequency, and φ = 0): the
    second harmonic's amplitude ¾ |m_a'| A² ω², m_a'/m_a along `axis` and Ca there (central differences
    of the boundary-element added mass at ± `amplitude`)."""
    index = 0 if axis == "x" else 1
    omega = 2 * math.pi * frequency
    result = {}
    for label, k_surface in (("linear free surface", omega**2 / G), ("phi = 0", math.inf)):
        ca = []
        for sign in (-1, 0, 1):
            c = list(center)
            c[index] += sign * amplitude
            ca.append(pfam.added_mass(c, radius, 1.0, 0.3, panels, body_panels, k_surface)[index])
        slope = (ca[2] - ca[0]) / (2 * amplitude)
        m_prime = RHO * math.pi * radius**2 * slope
        result[label] = (0.75 * abs(m_prime) * amplitude**2 * omega**2, slope / ca[1], ca[1])
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dirs", nargs="+")
    ap.add_argument("--axis", default="y", choices=["x", "y"])
    ap.add_argument("--frequency", type=float, default=3.0)
    ap.add_argument("--amplitude", type=float, default=0.01)
    ap.add_argument("--radius", type=float, default=0.055)
    ap.add_argument("--center", type=float, nargs=2, default=[0.5, 0.15])
    args = ap.parse_args()
    model = potential_flow_amplitude(args.axis, args.frequency, args.amplitude, args.center, args.radius)
    for label, (amp, rel, ca) in model.items():
        print(f"potential flow ({label}): Ca_{args.axis} {ca:.4f}, m_a'/m_a {rel:+.3f} 1/m, "
              f"second harmonic ¾|m_a'|A²ω² = {amp:.3f} N/m")
    for run in args.run_dirs:
        rows = periods(read(run), args.axis, args.frequency, args.radius)
        print(f"\n## {run}: {args.axis}, {args.frequency:g} Hz\n")
        print("period | unexplained (linear fit) | second harmonic / std F | unexplained with it | C cos 2ωt [N/m] | S sin 2ωt [N/m]")
        print("---: | ---: | ---: | ---: | ---: | ---:")
        for p, u, h, u2, c, s in rows:
            print(f"{p} | {u:.3f} | {h:.3f} | {u2:.3f} | {c:+.3f} | {s:+.3f}")
        c_mean = np.mean([r[4] for r in rows])
        s_mean = np.mean([r[5] for r in rows])
        print(f"\nworst unexplained {max(r[1] for r in rows):.3f} (linear fit), "
              f"{max(r[3] for r in rows):.3f} (with the second harmonic); mean C {c_mean:+.3f}, S {s_mean:+.3f} N/m, "
              f"amplitude {math.hypot(c_mean, s_mean):.3f} N/m")
    return 0


if __name__ == "__main__":
    sys.exit(main())
