#!/usr/bin/env python3
"""The driven cylinder in linear potential flow, in time from rest: the reference for its period-by-period Ca.

    python3 scripts/potential_flow_transient.py [--axis x|y] [--frequency 3] [--periods 10]
        [--amplitude 0.01] [--center 0.5 0.15] [--panels 2.5e-3] [--body-panels 256] [--csv FILE]

Why. scripts/potential_flow_added_mass.py gives Ca of the periodic state, e^{iωt} for all time. The driven
scenes start from rest: x = A sin(ωt) from t = 0, the water still. In the closed basin nothing damps the
sloshing that this start sets off, so the force keeps a part at the basin's own frequencies, and a fit of
F = −Ca ρπr² a + B v + c over one period takes some of it into Ca. Near a sloshing mode (2 Hz) that part is
large and Ca per period drifts away from the periodic value; this script gives the same fit applied to the
linear potential-flow force of the same start, so that a solver's Ca per period has a reference.

Derivation. φ(x, t) harmonic in the water (the basin's rectangle minus the circle, both at their rest
position: the amplitude is small), with
    ∂φ/∂n = U(t) e·n_b on the body (U the body's speed along e, n_b out of the body),
    ∂φ/∂n = 0 on the walls and the floor,
    ∂η/∂t = ∂φ/∂y and ∂φ/∂t = −g η on the free surface y = d (linearised kinematic and dynamic conditions).
Given φ on the free surface (φ_s) and U, the boundary-element system of potential_flow_added_mass.py (Green's
third identity, constant panels, midpoint collocation) gives ∂φ/∂y on the surface and φ on the body, both
linear: q_s = Q φ_s + U q_U, φ_b = P φ_s + U p_U. So the state (η, φ_s) obeys the linear system
dη/dt = Q φ_s + U q_U, dφ_s/dt = −g η, integrated here with the classical Runge–Kutta scheme (200 steps per
period), from η = φ_s = 0. The linearised pressure is p = −ρ ∂φ/∂t, so the force along e is
F = −∮ p e·n_b dΓ = ρ ∮ (P φ̇_s + U̇ p_U) e·n_b dΓ, with φ̇_s = −g η. With φ_s = 0 this is the high-frequency
limit F = −m_∞ U̇ (Ca 0.977 / 1.032 along x / y at the default centre). The fit per period is
scripts/driven_cylinder.py's, on the same kinematics: U = Aω cos ωt, U̇ = −Aω² sin ωt (the body starts
moving at Aω, as the scenes' forced oscillation does).

Prints Ca, B, c and the unexplained fraction per period, and the periodic-state Ca for comparison.
"""
import argparse
import importlib.util
import math
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent


def load(name):
    spec = importlib.util.spec_from_file_location(name, HERE / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


bem = load("potential_flow_added_mass")
driven = load("driven_cylinder")


def linear_operators(panels, kinds, normals, e):
    """Q, q_U, P, p_U: ∂φ/∂y on the surface and φ on the body from φ_s and U (module docstring)."""
    gmat, hmat = bem.influence(panels, normals)
    n = len(panels)
    surface = kinds == "surface"
    body = kinds == "body"
    c = 0.5 * np.eye(n) + hmat
    # Unknowns: φ off the surface, q = ∂φ/∂n on it. ½φ + Hφ − Gq = 0.
    a = c.copy()
    a[:, surface] = -gmat[:, surface]
    q_body = np.where(body, normals @ e, 0.0)  # ∂φ/∂n (out of the water) for U = 1
    from_surface = np.linalg.solve(a, -c[:, surface])   # response to φ_s
    from_speed = np.linalg.solve(a, gmat @ q_body)      # response to U
    return (from_surface[surface], from_speed[surface], from_surface[body], from_speed[body])


def simulate(args):
    e = np.zeros(2)
    e["xy".index(args.axis)] = 1.0
    panels, kinds, normals, lengths = bem.basin_panels(args.center, args.radius, args.width, args.depth,
                                                   args.panels, args.body_panels)
    q_s, q_u, p_b, p_u = linear_operators(panels, kinds, normals, e)
    body = kinds == "body"
    # ρ ∮ (·) e·n_b dΓ on the body, n_b = −n.
    weight = args.density * (-normals[body] @ e) * lengths[body]
    force_of_surface = weight @ p_b          # per unit φ̇_s
    force_of_acceleration = weight @ p_u     # per unit U̇: −m_∞
    # The surface's own frequencies (a check that the discrete system is neutrally stable).
    eig = np.linalg.eigvals(args.gravity * q_s)
    omega = 2 * math.pi * args.frequency
    amp = args.amplitude

    def speed(t):
        return amp * omega * math.cos(omega * t)

    def rhs(t, state):
        m = len(state) // 2
        eta, phi = state[:m], state[m:]
        return np.concatenate([q_s @ phi + speed(t) * q_u, -args.gravity * eta])

    steps = args.steps_per_period * args.periods
    dt = 1.0 / (args.frequency * args.steps_per_period)
    m = int(q_s.shape[0])
    state = np.zeros(2 * m)
    rows = []
    for k in range(steps + 1):
        t = k * dt
        eta = state[:m]
        accel = -amp * omega**2 * math.sin(omega * t)
        force = force_of_surface @ (-args.gravity * eta) + force_of_acceleration * accel
        rows.append((t, force, speed(t), accel))
        if k == steps:
            break
        k1 = rhs(t, state)
        k2 = rhs(t + dt / 2, state + dt / 2 * k1)
        k3 = rhs(t + dt / 2, state + dt / 2 * k2)
        k4 = rhs(t + dt, state + dt * k3)
        state = state + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    rows = np.array(rows)
    m_inf = -force_of_acceleration / (args.density * math.pi * args.radius**2)
    return rows, m_inf, eig


def parser():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--axis", choices=["x", "y"], default="x")
    ap.add_argument("--frequency", type=float, default=3.0)
    ap.add_argument("--periods", type=int, default=10)
    ap.add_argument("--amplitude", type=float, default=0.01)
    bem.add_basin_arguments(ap)
    ap.add_argument("--density", type=float, default=1000.0)
    ap.add_argument("--gravity", type=float, default=9.81)
    ap.add_argument("--steps-per-period", type=int, default=200)
    ap.add_argument("--csv", type=Path, help="write t, force, v, a here")
    ap.add_argument("--run", type=Path, action="append", default=[],
                    help="a `plunge run` of the same case (RUN/timeseries.csv): its Ca per period beside the "
                         "reference, and the largest relative difference over periods 2 on (repeatable)")
    return ap


def fit(rows, args):
    """driven_cylinder.fit_periods on simulate()'s rows (t, force, v, a)."""
    a = args.axis
    ts = {"t": rows[:, 0], f"force_{a}": rows[:, 1], f"body_v{a}": rows[:, 2], f"body_a{a}": rows[:, 3]}
    return driven.fit_periods(ts, a, args.frequency, args.radius, args.density)


def reference_periods(axis, frequency, periods=10):
    """The fit per period of the linear transient, default geometry."""
    args = parser().parse_args(["--axis", axis, "--frequency", str(frequency), "--periods", str(periods)])
    rows, _, _ = simulate(args)
    return fit(rows, args)


def main(argv=None):
    ap = parser()
    args = ap.parse_args(argv)
    rows, m_inf, eig = simulate(args)
    if args.csv:
        np.savetxt(args.csv, rows, delimiter=",", header="t,force,v,a", comments="")
    # g·Q's eigenvalues are ω² of the surface's modes: one zero (a uniform φ_s), the rest positive.
    modes = np.sort(eig.real)
    lowest = math.sqrt(modes[1]) / (2 * math.pi) if len(modes) > 1 and modes[1] > 0 else float("nan")
    unstable = modes[0] < -1e-6 * abs(modes[-1]) or np.max(np.abs(eig.imag)) > 1e-6 * abs(modes[-1])
    periods = fit(rows, args)
    k = (2 * math.pi * args.frequency) ** 2 / args.gravity
    center = tuple(args.center)
    periodic = bem.added_mass(center, args.radius, args.width, args.depth, args.panels, args.body_panels, k)
    print(f"linear potential flow from rest: {args.axis}, {args.frequency:g} Hz, {args.amplitude * 1e3:g} mm, "
          f"panels {args.panels * 1e3:g} mm / {args.body_panels}; Ca_inf {m_inf:.4f}; "
          f"periodic-state Ca {periodic['xy'.index(args.axis)]:.4f}; lowest sloshing mode {lowest:.3f} Hz"
          + ("; WARNING: the discrete surface has a growing mode" if unstable else ""))
    runs = [driven.fit_periods(driven.read(r), args.axis, args.frequency, args.radius, args.density)
            for r in args.run]
    print("period | Ca | B | c | unexplained" + "".join(f" | Ca of {r}" for r in args.run))
    print("---: | ---: | ---: | ---: | ---:" + " | ---:" * len(args.run))
    for p in periods:
        line = f"{p['period']} | {p['Ca']:.3f} | {p['B']:.2f} | {p['c']:.2f} | {p['unexplained']:.3f}"
        for r in runs:
            match = [q for q in r if q["period"] == p["period"]]
            line += f" | {match[0]['Ca']:.3f}" if match else " | –"
        print(line)
    for path, r in zip(args.run, runs):
        pairs = [(q["Ca"], p["Ca"]) for q in r for p in periods if q["period"] == p["period"] and q["period"] >= 2]
        worst = max(abs(a / b - 1) for a, b in pairs)
        print(f"{path}: Ca within {100 * worst:.1f} % of the transient reference in periods 2–{len(pairs) + 1}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
