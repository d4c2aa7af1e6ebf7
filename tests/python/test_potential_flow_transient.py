"""scripts/potential_flow_transient.py: the driven cylinder's linear potential-flow reference from rest.

Coarse panels (5 mm on the basin, 128 on the body) keep each case to about a second."""

import importlib.util
import math

from conftest import ROOT


def load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "scripts" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


transient = load("potential_flow_transient")
periodic = load("potential_flow_added_mass")
COARSE = ["--panels", "5e-3", "--body-panels", "128"]


def case(*argv):
    args = transient.parser().parse_args(list(argv) + COARSE)
    rows, ca_inf, eig = transient.simulate(args)
    return args, transient.fit(rows, args), ca_inf, eig


def test_the_high_frequency_limit_is_the_periodic_solvers_with_phi_zero_on_the_surface():
    for axis in "xy":
        args, _, ca_inf, _ = case("--axis", axis, "--periods", "1")
        expected = periodic.added_mass(tuple(args.center), args.radius, args.width, args.depth, args.panels,
                                       args.body_panels, math.inf)["xy".index(axis)]
        assert abs(ca_inf - expected) < 1e-9, (axis, ca_inf, expected)


def test_the_discrete_free_surface_is_neutrally_stable_with_its_first_mode_near_the_empty_basins():
    _, _, _, eig = case("--periods", "1")
    modes = sorted(eig.real)
    assert modes[0] > -1e-6 * modes[-1] and max(abs(eig.imag)) < 1e-6 * modes[-1]
    # Empty basin, first antisymmetric mode: ω² = g k tanh(k d), k = π / 1 m, d = 0.3 m (0.758 Hz); the cylinder
    # lowers it a little.
    first = math.sqrt(modes[1]) / (2 * math.pi)
    empty = math.sqrt(9.81 * math.pi * math.tanh(0.3 * math.pi)) / (2 * math.pi)
    assert 0.9 * empty < first < empty, (first, empty)


def test_far_from_the_sloshing_modes_the_transient_gives_the_periodic_states_ca():
    # At 3 Hz the waves the start sets off are small at the cylinder's depth: every period after the first
    # within 1.5 % of the periodic state's Ca, along both axes.
    for axis in "xy":
        args, periods, _, _ = case("--axis", axis, "--frequency", "3")
        k = (2 * math.pi * 3.0) ** 2 / 9.81
        ca = periodic.added_mass(tuple(args.center), args.radius, args.width, args.depth, args.panels,
                                 args.body_panels, k)["xy".index(axis)]
        worst = max(abs(p["Ca"] / ca - 1) for p in periods[1:])
        assert worst < 0.015, (axis, worst, ca, [round(p["Ca"], 3) for p in periods])
        assert all(p["unexplained"] < 0.01 for p in periods[1:])


def test_near_a_sloshing_mode_the_transient_moves_ca_away_from_the_periodic_state():
    # At 2 Hz, horizontally, the periodic state's Ca is 0.60 while the first ten periods from rest give
    # 0.75–0.91: the difference the driven scenes showed against the periodic value.
    _, periods, _, _ = case("--axis", "x", "--frequency", "2")
    assert all(0.7 < p["Ca"] < 0.95 for p in periods[1:]), [round(p["Ca"], 3) for p in periods]
