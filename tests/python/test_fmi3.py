"""The FMI 3.0 FMU through fmpy: both FMUs validate clean, simulate_fmu runs the FMI 3 one, FMI 2 and FMI 3
give the same bits over a prescribed entry, the early return lands within one sub-step of the contact the
FMI 2 run shows, and fmi3GetDirectionalDerivative gives the added mass."""

import math
import zipfile
from pathlib import Path

import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from conftest import COARSE_DX, REAL_OUTPUTS, Entry

INTEGER_OUTPUTS = ["solver.substeps", "solver.ppe_iterations"]


class Slave3:
    """An FMU3Slave with the FMU's variables by name."""

    def __init__(self, fmu3_path, tmp_path, name="plunge3", early_return=False):
        self.md = read_model_description(str(fmu3_path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        folder = extract(str(fmu3_path), unzipdir=str(tmp_path / name))
        self.fmu = FMU3Slave(guid=self.md.guid, unzipDirectory=folder,
                             modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate(earlyReturnAllowed=early_return)
        self.t = 0.0

    def initialize(self, inputs, parameters=None):
        self.fmu.enterInitializationMode(startTime=0.0)
        self.set({"numerics.dx": COARSE_DX, **(parameters or {}), **inputs})
        self.fmu.setInt32([self.vr["numerics.threads"]], [1])
        self.fmu.exitInitializationMode()
        return self

    def set(self, values):
        for name, value in values.items():
            self.fmu.setFloat64([self.vr[name]], [float(value)])

    def get(self, *names):
        return self.fmu.getFloat64([self.vr[n] for n in names])

    def step(self, h, inputs):
        """One doStep from the instance's time; returns (early return, last successful time)."""
        self.set(inputs)
        _, _, early, last = self.fmu.doStep(currentCommunicationPoint=self.t, communicationStepSize=h)
        self.t = last
        return early, last

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def slave2(unzipped, model_description, vr, inputs):
    fmu = FMU2Slave(guid=model_description.guid, unzipDirectory=str(unzipped),
                    modelIdentifier=model_description.coSimulation.modelIdentifier, instanceName="plunge2")
    fmu.instantiate(loggingOn=False)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setReal([vr["numerics.dx"]], [COARSE_DX])
    fmu.setInteger([vr["numerics.threads"]], [1])
    fmu.setReal([vr[n] for n in inputs], [float(v) for v in inputs.values()])
    fmu.exitInitializationMode()
    return fmu


def test_both_fmus_validate_clean(fmu_path, fmu3_path):
    assert validate_fmu(str(fmu_path)) == []
    assert validate_fmu(str(fmu3_path)) == []
    md = read_model_description(str(fmu3_path))
    assert md.fmiVersion == "3.0"
    cs = md.coSimulation
    assert cs.modelIdentifier == "plunge"
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate and cs.canHandleVariableCommunicationStepSize
    assert cs.providesIntermediateUpdate and cs.mightReturnEarlyFromDoStep
    assert cs.canReturnEarlyAfterIntermediateUpdate and not cs.hasEventMode
    with zipfile.ZipFile(fmu3_path) as z:
        xml = z.read("modelDescription.xml").decode()
        assert "binaries/x86_64-linux/plunge.so" in z.namelist()
    assert 'providesDirectionalDerivatives="true"' in xml
    outputs = {v.valueReference: v for v in md.modelVariables if v.causality == "output"}
    force_y = next(u for u in md.outputs if u.variable.name == "force.y")
    assert sorted(d.name for d in force_y.dependencies) == ["body.ax", "body.ay"]
    assert len(md.outputs) == len(outputs)


def test_simulate_fmu_runs_the_fmi3_fmu_and_a_held_cylinder_feels_its_buoyancy(fmu3_path):
    result = simulate_fmu(
        str(fmu3_path), start_time=0.0, stop_time=0.02, step_size=1e-3, output_interval=1e-3,
        start_values={"numerics.dx": COARSE_DX, "numerics.threads": 1, "body.y": 0.15},
        output=["force.y", "added_mass"],
    )
    assert result["time"][-1] == pytest.approx(0.02)
    buoyancy = 1000.0 * 9.81 * math.pi * 0.055**2
    assert result["force.y"][-1] == pytest.approx(buoyancy, rel=0.1)
    assert all(math.isfinite(f) for f in result["force.y"])


def test_fmi2_and_fmi3_outputs_are_bit_equal_over_a_prescribed_entry(
        fmu3_path, unzipped, model_description, vr, tmp_path):
    entry, h = Entry(), 1e-3
    two = slave2(unzipped, model_description, vr, entry.inputs(0.0))
    three = Slave3(fmu3_path, tmp_path).initialize(entry.inputs(0.0))
    try:
        for k in range(30):
            t = k * h
            two.setReal([vr[n] for n in entry.inputs(t)], list(entry.inputs(t).values()))
            two.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            three.t = t
            early, last = three.step(h, entry.inputs(t))
            assert not early and last == pytest.approx(t + h, abs=1e-15)
            reals2 = two.getReal([vr[n] for n in REAL_OUTPUTS])
            reals3 = three.get(*REAL_OUTPUTS)
            assert reals2 == reals3, f"step {k}"
            ints2 = two.getInteger([vr[n] for n in INTEGER_OUTPUTS])
            ints3 = three.fmu.getInt32([three.vr[n] for n in INTEGER_OUTPUTS])
            assert ints2 == ints3, f"step {k}"
        assert reals3[REAL_OUTPUTS.index("force.y")] > 0.0, "the cylinder is in the water by 30 ms"
    finally:
        two.terminate()
        two.freeInstance()
        three.free()


def test_the_early_return_lands_within_one_substep_of_the_contact_the_fmi2_run_shows(
        fmu3_path, unzipped, model_description, vr, tmp_path):
    # The bottom starts 50 mm above the still water, falling at 2 m/s (at the water at 25 ms).
    entry, t_end = Entry(speed=2.0, gap=0.05), 0.035
    # FMI 2 at 1 ms steps, the sync grid: each output is the end of a sub-step (the stable step is longer
    # at this spacing), so the first with a pressure load is the sub-step of the contact.
    two, h2 = slave2(unzipped, model_description, vr, entry.inputs(0.0)), 1e-3
    contact2 = None
    try:
        for k in range(round(t_end / h2)):
            t = k * h2
            two.setReal([vr[n] for n in entry.inputs(t)], list(entry.inputs(t).values()))
            two.doStep(currentCommunicationPoint=t, communicationStepSize=h2)
            if two.getReal([vr["force.pressure.y"]])[0] != 0.0:
                contact2 = t + h2
                break
    finally:
        two.terminate()
        two.freeInstance()
    assert contact2 is not None and 0.01 < contact2 < t_end
    # FMI 3 with early return allowed, 5 ms steps (several sub-steps each): one returns early at the
    # contact, unless the contact falls on a step's end.
    three, h3 = Slave3(fmu3_path, tmp_path, early_return=True).initialize(entry.inputs(0.0)), 5e-3
    try:
        returned = None
        while three.t < t_end and returned is None:
            before = three.get("force.pressure.y")[0]
            next_point = (math.floor(three.t / h3 + 1e-6) + 1) * h3
            early, last = three.step(next_point - three.t, entry.inputs(three.t))
            if early:
                assert before == 0.0
                returned = last
        assert returned is not None, "no early return before 35 ms (or the contact fell on a step end)"
        pressure, dt = three.get("force.pressure.y", "solver.dt")
        assert pressure != 0.0
        print(f"contact: FMI 2 at {contact2 * 1e3:.3f} ms (steps of 1 ms), FMI 3 early return at "
              f"{returned * 1e3:.3f} ms (sub-step {dt * 1e3:.3f} ms)")
        assert abs(returned - contact2) <= max(dt, h2) + 1e-12
        # The next step starts where it returned and runs to the next communication point.
        next_point = (math.floor(returned / h3 + 1e-6) + 1) * h3
        early, last = three.step(next_point - returned, entry.inputs(returned))
        assert not early and last == pytest.approx(next_point, abs=1e-15)
    finally:
        three.free()


def test_the_directional_derivative_is_minus_the_added_mass_and_the_slope_of_the_load(fmu3_path, tmp_path):
    held = {"body.x": 0.5, "body.y": 0.15, "body.vx": 0.0, "body.vy": 0.0, "body.ax": 0.0, "body.ay": 0.0}
    three = Slave3(fmu3_path, tmp_path).initialize(held)
    try:
        for _ in range(3):
            three.step(2e-3, held)
        (added_mass,) = three.get("added_mass")
        assert added_mass > 5.0
        vr = three.vr
        (dfy,) = three.fmu.getDirectionalDerivative([vr["force.y"]], [vr["body.ay"]], [1.0])
        assert dfy == pytest.approx(-added_mass, rel=0.02)
        # The derivative against the load's actual response: the same step from the same state with
        # body.ay = 0, +1 and -1 m/s2. The response is linear, and the added mass (measured from the
        # pressure response to a unit acceleration at the last step's end) is its slope to within the
        # discretisation: 15 % below it at this spacing (18 mm), 5 % at 10 mm.
        state = three.fmu.getFMUState()
        t, forces = three.t, {}
        for ay in (0.0, 1.0, -1.0):
            three.fmu.setFMUState(state)
            three.t = t
            three.step(2e-3, {**held, "body.ay": ay})
            (forces[ay],) = three.get("force.y")
        three.fmu.freeFMUState(state)
        up, down = forces[1.0] - forces[0.0], forces[0.0] - forces[-1.0]
        print(f"added mass {added_mass:.4f} kg/m, dF_y/da_y {dfy:.4f}, response {up:.4f} N/m per m/s2")
        assert up == pytest.approx(down, rel=1e-3)
        assert up == pytest.approx(dfy, rel=0.2)
    finally:
        three.free()


def test_every_fmi3_function_is_exported_with_the_standards_prototype(fmu3_path, tmp_path):
    """Every function type of fmpy's fmi3FunctionTypes.h is exported by the library (fmpy resolves them
    all at load), and include/plunge.h compiles after fmi3Functions.h, so each prototype is the standard's."""
    import ctypes
    import re
    import subprocess

    import fmpy

    from conftest import ROOT

    headers = Path(fmpy.__file__).parent / "c-code"
    names = re.findall(r"(fmi3\w+)TYPE\s*\(", (headers / "fmi3FunctionTypes.h").read_text())
    assert len(names) > 60, names
    folder = extract(str(fmu3_path), unzipdir=str(tmp_path / "symbols"))
    library = ctypes.CDLL(str(Path(folder) / "binaries" / "x86_64-linux" / "plunge.so"))
    missing = [n for n in names if not hasattr(library, n)]
    assert missing == []
    source = tmp_path / "prototypes.c"
    source.write_text('#include "fmi2Functions.h"\n#include "fmi3Functions.h"\n#include "plunge.h"\n'
                      "int main(void) { return fmi3GetVersion()[0] == '3' ? 0 : 1; }\n")
    exe = tmp_path / "prototypes"
    build = subprocess.run(
        ["gcc", "-std=c99", "-Wall", "-Wextra", "-Werror", f"-I{headers}", f"-I{ROOT / 'include'}", str(source),
         str(Path(folder) / "binaries" / "x86_64-linux" / "plunge.so"), "-o", str(exe)],
        capture_output=True, text=True,
    )
    assert build.returncode == 0, build.stderr
    assert subprocess.run([str(exe)]).returncode == 0
