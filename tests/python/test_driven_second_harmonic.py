"""scripts/driven_second_harmonic.py: the second harmonic of a driven cylinder's force.

Synthetic time series (known Ca, B, c and second harmonic) for the fit; coarse panels (5 mm on the basin,
128 on the body) for the potential-flow part."""

import importlib.util
import math

import numpy as np

from conftest import ROOT

spec = importlib.util.spec_from_file_location("h2", ROOT / "scripts" / "driven_second_harmonic.py")
h2 = importlib.util.module_from_spec(spec)
spec.loader.exec_module(h2)


def synthetic(ca, damping, offset, c2, s2, frequency=3.0, amplitude=0.01, noise=0.0):
    t = np.linspace(0, 10 / frequency, 10 * 160 + 1)
    w = 2 * math.pi * frequency
    v = amplitude * w * np.cos(w * t)
    a = -amplitude * w * w * np.sin(w * t)
    mass = 1000.0 * math.pi * 0.055**2
    force = -ca * mass * a + damping * v + offset + c2 * np.cos(2 * w * t) + s2 * np.sin(2 * w * t)
    force += noise * np.random.default_rng(7).standard_normal(t.size)
    return {"t": t, "force_y": force, "body_vy": v, "body_ay": a}


def test_a_pure_linear_force_leaves_nothing_unexplained_and_no_second_harmonic():
    rows = h2.periods(synthetic(0.99, 3.0, 93.2, 0.0, 0.0), "y", 3.0, 0.055)
    assert len(rows) == 9
    for _, unexplained, harmonic, unexplained2, c, s in rows:
        assert unexplained < 1e-9 and harmonic < 1e-9 and unexplained2 < 1e-9 and abs(c) < 1e-9 and abs(s) < 1e-9


def test_the_fit_recovers_a_known_second_harmonic_and_removes_it_from_the_unexplained_part():
    rows = h2.periods(synthetic(0.99, 3.0, 93.2, 0.8, -0.4, noise=0.1), "y", 3.0, 0.055)
    for _, unexplained, harmonic, unexplained2, c, s in rows:
        assert abs(c - 0.8) < 0.05 and abs(s + 0.4) < 0.05
        # The linear fit cannot take a second harmonic; with it in the fit only the noise is left.
        assert unexplained > 0.02 and unexplained2 < 0.5 * unexplained


def test_potential_flow_gives_no_second_harmonic_across_the_symmetric_basin_and_one_along_y():
    along_x = h2.potential_flow_amplitude("x", 3.0, 0.01, (0.5, 0.15), 0.055, panels=5e-3, body_panels=128)
    along_y = h2.potential_flow_amplitude("y", 3.0, 0.01, (0.5, 0.15), 0.055, panels=5e-3, body_panels=128)
    for label in along_x:
        assert along_x[label][0] < 1e-3 * along_y[label][0]
        # The added mass falls toward the free surface.
        assert along_y[label][1] < 0 and along_y[label][0] > 0.1
