"""The FMU's directional derivative through fmpy: ∂force.y/∂body.ay is −added_mass for a held cylinder,
and a master that takes the added mass from the standard's derivative alone (no plunge output) couples a
light body, density 100, stably and within 5 mm of the solver's own free fall up to contact + 0.3 s."""
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))
from plunge import FreeFallCase, Fluid, compare_penetration, contact_time, monolithic_run, run_free_fall  # noqa: E402

DX = 0.018


def test_the_derivative_of_the_force_by_the_acceleration_is_minus_the_added_mass(fmu_path):
    with Fluid(fmu_path) as fluid:
        fluid.initialize({"numerics.dx": DX, "numerics.threads": 1},
                         {"body.x": 0.5, "body.y": 0.15, "body.vx": 0.0, "body.vy": 0.0})
        for _ in range(3):
            fluid.do_step(0.002)
        jacobian = fluid.force_acceleration_derivative()
        (added_mass,) = fluid.get("added_mass")
        assert added_mass > 5.0
        assert jacobian[1, 1] == pytest.approx(-added_mass, rel=0.02)
        assert jacobian[0, 0] < 0 and abs(jacobian[0, 1]) < 0.05 * added_mass


def test_a_light_body_coupled_through_the_derivative_alone_follows_the_monolithic_drop(fmu_path, tmp_path):
    case = FreeFallCase(scheme="implicit", density=100.0, dx=DX, t_end=0.62, threads=1,
                        added_mass_source="derivative")
    coupled = run_free_fall(case, fmu_path)
    assert coupled.completed, coupled.stop_reason
    mono = monolithic_run(100.0, DX, 0.62, tmp_path / "mono", threads=1)
    contact = contact_time(0.855 - 0.055 - 0.3)  # released from rest with its bottom 0.5 m above the water
    cmp = compare_penetration(coupled, mono, contact, 0.3)
    print(f"density 100, derivative-coupled: max |penetration difference| {1e3 * cmp['max_abs']:.2f} mm "
          f"to t = {cmp['until']:.3f} s (contact {contact:.3f} s)")
    assert cmp["until"] > contact + 0.29
    assert cmp["max_abs"] < 5e-3, cmp["max_abs"]
