"""The FMU through fmpy: validation, simulate_fmu against `plunge run`, and the low-level FMU2Slave API."""

import csv
import math
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from conftest import COARSE_DX, REAL_OUTPUTS, ROOT, Entry


def test_validate_fmu_reports_no_problems(fmu_path):
    assert validate_fmu(str(fmu_path)) == []


def entry_signal(entry, t_end):
    t = np.array([0.0, t_end])
    signal = np.zeros(2, dtype=[("time", float), ("body.x", float), ("body.y", float), ("body.vx", float), ("body.vy", float)])
    signal["time"] = t
    signal["body.x"] = entry.x
    signal["body.y"] = entry.y0 - entry.speed * t
    signal["body.vy"] = -entry.speed
    return signal


def plunge_run(tmp_path, entry, dx, t_end, interval):
    """`plunge run` of the default scene with the same prescribed constant-speed motion."""
    out = tmp_path / "run"
    subprocess.run(
        [
            str(ROOT / "target" / "release" / "plunge"), "run", "--out", str(out), "--no-plots", "--no-snapshots",
            "--set", "body.motion=prescribed",
            "--set", f"body.center=[{entry.x!r}, {entry.y0!r}]",
            "--set", f"body.velocity=[0.0, {-entry.speed!r}]",
            "--set", f"numerics.dx={dx!r}",
            "--set", f"run.t_end={t_end!r}",
            "--set", f"run.output_interval={interval!r}",
            "--set", "run.picture_times=[]",
            # Land on every output time, as the FMU does on every communication point.
            "--set", "run.step_to_outputs=true",
        ],
        cwd=ROOT, check=True, capture_output=True,
    )
    with open(out / "timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    return {float(r["t"]): float(r["force_y"]) for r in rows}


def test_simulate_fmu_entry_agrees_with_plunge_run(fmu_path, tmp_path):
    entry, t_end, h = Entry(), 0.04, 0.002
    result = simulate_fmu(
        str(fmu_path), start_time=0.0, stop_time=t_end, step_size=h, output_interval=h,
        start_values={"numerics.dx": COARSE_DX}, input=entry_signal(entry, t_end),
        output=["force.y", "penetration"],
    )
    reference = plunge_run(tmp_path, entry, COARSE_DX, t_end, h)
    fmu = {round(t, 9): f for t, f in zip(result["time"], result["force.y"])}
    common = sorted(t for t in reference if round(t, 9) in fmu and t > 0)
    assert len(common) >= 15, (sorted(reference), sorted(fmu))
    scale = max(abs(reference[t]) for t in common)
    assert scale > 10.0, "the cylinder entered the water"
    worst = max(abs(fmu[round(t, 9)] - reference[t]) for t in common)
    assert worst <= 1e-6 * scale, f"largest difference {worst} N/m against {scale} N/m"
    assert result["penetration"][-1] == pytest.approx(entry.speed * t_end - 0.004, abs=1e-9)


def run_entry(slave, h, t_end, parameters=None):
    """Steps a constant-speed entry; returns {t: (outputs, substeps)} at the end of each step."""
    entry = Entry()
    slave.initialize(parameters=parameters, inputs=entry.inputs(0.0))
    out = {}
    for k in range(round(t_end / h)):
        slave.step(h, entry.inputs(k * h))
        substeps = slave.fmu.getInteger([slave.vr["solver.substeps"]])[0]
        out[round((k + 1) * h, 9)] = (slave.get(*REAL_OUTPUTS), substeps)
    return out


def test_get_and_set_state_reproduce_outputs_bit_for_bit(make_slave):
    s = make_slave("round trip")
    entry = Entry()
    s.initialize(inputs=entry.inputs(0.0))
    h = 0.002
    for k in range(5):
        s.step(h, entry.inputs(k * h))
    state = s.fmu.getFMUstate()
    t_saved = s.t
    first = []
    for k in range(5, 10):
        s.step(h, entry.inputs(k * h))
        first.append(s.get(*REAL_OUTPUTS))
    s.fmu.setFMUstate(state)
    s.t = t_saved
    second = []
    for k in range(5, 10):
        s.step(h, entry.inputs(k * h))
        second.append(s.get(*REAL_OUTPUTS))
    assert first == second
    s.fmu.freeFMUstate(state)


def test_serialized_state_continues_bit_for_bit_in_a_fresh_instance(make_slave):
    a = make_slave("a")
    entry = Entry()
    a.initialize(inputs=entry.inputs(0.0))
    h = 0.002
    for k in range(5):
        a.step(h, entry.inputs(k * h))
    state = a.fmu.getFMUstate()
    blob = a.fmu.serializeFMUstate(state)
    expected = []
    for k in range(5, 10):
        a.step(h, entry.inputs(k * h))
        expected.append(a.get(*REAL_OUTPUTS))
    b = make_slave("b")
    b.initialize(inputs=entry.inputs(0.0))
    restored = b.fmu.deSerializeFMUstate(blob)
    b.fmu.setFMUstate(restored)
    b.t = 5 * h
    got = []
    for k in range(5, 10):
        b.step(h, entry.inputs(k * h))
        got.append(b.get(*REAL_OUTPUTS))
    assert got == expected


def test_two_instances_side_by_side_give_identical_outputs(make_slave):
    a, b = make_slave("a"), make_slave("b")
    entry = Entry()
    a.initialize(inputs=entry.inputs(0.0))
    b.initialize(inputs=entry.inputs(0.0))
    h = 0.002
    for k in range(10):
        a.step(h, entry.inputs(k * h))
        b.step(h, entry.inputs(k * h))
        assert a.get(*REAL_OUTPUTS) == b.get(*REAL_OUTPUTS), f"step {k}"


def test_force_history_does_not_depend_on_the_communication_step(make_slave):
    """h = 1 ms and h = 5 ms on a constant-speed entry: the solver's sub-steps land on every multiple of
    numerics.sync_interval (1 ms by default) whatever the master's step, so the internal steps coincide.
    The outputs agree to rounding: the prescribed path x + v s is evaluated from the last step's start,
    1 ms or 5 ms back, which can differ in the last bit (measured: bit-identical to 35 ms, then 1e-14
    relative)."""
    t_end = 0.04
    fine = run_entry(make_slave("1 ms"), 0.001, t_end, {})
    coarse = run_entry(make_slave("5 ms"), 0.005, t_end, {})
    k = REAL_OUTPUTS.index("force.y")
    common = sorted(set(fine) & set(coarse))
    assert len(common) == 8
    for t in common:
        a, b = fine[t][0], coarse[t][0]
        for name, x, y in zip(REAL_OUTPUTS, a, b):
            if name.startswith("force_mean"):
                continue  # a mean over the communication step: 1 ms against 5 ms by definition
            if name == "added_mass":
                # Estimated at each communication step's end by two response solves warm-started from the
                # previous estimate (1 ms or 5 ms earlier), to numerics.response_tolerance: equal to what
                # that tolerance leaves, not to the bit (measured: 4.2e-5 relative at 0.1, the default;
                # 5e-9 at 1e-5), far below the estimate's discretisation error (5-15 %).
                assert abs(x - y) <= 1e-4 * max(abs(x), 1.0), (t, name, x, y)
                continue
            assert abs(x - y) <= 1e-10 * max(abs(x), 1.0), (t, name, x, y)
    # The substeps of five 1 ms steps add up to those of one 5 ms step.
    for t in common:
        window = [tt for tt in fine if 0 <= round((t - tt) * 1000) < 5]
        assert len(window) == 5
        assert coarse[t][1] == sum(fine[tt][1] for tt in window), t
    peak = max(abs(fine[t][0][k]) for t in common)
    assert peak > 10.0, "the entry must load the cylinder for the comparison to mean something"
    exact = [i for i, name in enumerate(REAL_OUTPUTS) if not (name.startswith("force_mean") or name == "added_mass")]
    identical = sum(all(fine[t][0][i] == coarse[t][0][i] for i in exact) for t in common)
    worst = max(abs(fine[t][0][k] - coarse[t][0][k]) for t in common)
    print(f"force.y, h = 1 ms vs 5 ms: {identical} of {len(common)} common points bit-identical, largest "
          f"difference {worst:.3g} N/m of a {peak:.1f} N/m peak")


def test_buoyancy_of_a_cylinder_held_fifteen_centimetres_deep(make_slave):
    """Held at rest with its centre 0.15 m under the still water: force.y = ρ g π r² = 93.2 N/m."""
    s = make_slave("buoyancy")
    s.initialize(parameters={"numerics.dx": 0.01}, inputs={"body.x": 0.5, "body.y": 0.15, "body.vx": 0.0, "body.vy": 0.0})
    h = 0.01
    forces = []
    while s.t < 0.5 - 1e-9:
        s.step(h)
        if s.t > 0.3:
            forces.append(s.get("force.y")[0])
    mean = float(np.mean(forces))
    exact = 1000.0 * 9.81 * math.pi * 0.055**2
    print(f"buoyancy through the FMU at dx = 0.01 m: force.y = {mean:.2f} N/m (exact {exact:.2f})")
    assert abs(mean - 93.2) <= 0.03 * 93.2, forces


def test_resources_are_found_in_a_folder_whose_path_has_a_space(make_slave, unzipped):
    assert " " in str(unzipped)
    s = make_slave("space")
    s.initialize()  # reads resources/default_scene.toml through a %20 URI
    assert s.get("basin.water_depth")[0] == 0.3
    assert s.get("numerics.dx")[0] == COARSE_DX


def test_a_refused_input_leaves_a_state_to_restore(make_slave):
    from fmpy.fmi1 import FMICallException

    s = make_slave("refused")
    entry = Entry()
    s.initialize(inputs=entry.inputs(0.0))
    state = s.fmu.getFMUstate()
    with pytest.raises(FMICallException):
        s.step(0.002, {"body.y": 0.01})
    s.t = 0.0
    s.fmu.setFMUstate(state)
    s.step(0.002, entry.inputs(0.0))
    assert s.get("penetration")[0] == pytest.approx(entry.speed * 0.002 - 0.004, abs=1e-12)
