"""Bad input from a coupling master, through fmpy: each gives the right status and a log message, and
after an error the last saved state is restored and the run continues where it was."""

import math
import subprocess
import sys

import pytest

from conftest import COARSE_DX, ROOT

from plunge import FMUError
from plunge import Fluid as PlungeFMU

H = 0.002
SPEED = 1.0
Y0 = 0.3 + 0.055 + 0.002


def inputs(t):
    """A constant-speed entry from 2 mm above the still water."""
    return {"body.x": 0.5, "body.y": Y0 - SPEED * t, "body.vx": 0.0, "body.vy": -SPEED, "body.ax": 0.0, "body.ay": 0.0}


@pytest.fixture
def running(fmu_path):
    """An instance three steps into an entry, with the state saved there."""
    fmu = PlungeFMU(fmu_path, name="bad input")
    fmu.initialize({"numerics.dx": COARSE_DX, "numerics.threads": 1}, inputs(0.0))
    for _ in range(3):
        fmu.set(inputs(fmu.t))
        assert fmu.do_step(H) == 0
    saved = fmu.save()
    # The reference: the next two steps from the saved state, undisturbed.
    expected = []
    for _ in range(2):
        fmu.set(inputs(fmu.t))
        fmu.do_step(H)
        expected.append(fmu.get("force.y", "penetration"))
    fmu.restore(saved)
    yield fmu, saved, expected
    fmu.close()


def assert_refused(fmu, action, status, *words):
    before = len(fmu.messages)
    with pytest.raises(FMUError) as error:
        action()
    assert error.value.status == status, error.value
    logged = fmu.messages[before:]
    assert logged and all(w in logged[-1] for w in words), logged
    assert logged[-1].startswith("[Error] logStatusError")


def assert_restores_and_continues(fmu, saved, expected):
    fmu.restore(saved)
    got = []
    for _ in range(2):
        fmu.set(inputs(fmu.t))
        assert fmu.do_step(H) == 0
        got.append(fmu.get("force.y", "penetration"))
    assert got == expected, "the restored run continues bit for bit"


@pytest.mark.parametrize("name,value", [("body.y", math.nan), ("body.x", math.inf), ("body.vy", -math.inf),
                                        ("body.ay", math.nan)])
def test_non_finite_kinematics_are_refused_with_a_message(running, name, value):
    fmu, saved, expected = running
    assert_refused(fmu, lambda: fmu.set({name: value}), 3, name, "must be finite")
    assert_restores_and_continues(fmu, saved, expected)


def test_a_teleporting_body_is_a_warning_with_a_message_and_the_step_is_taken(running):
    fmu, saved, expected = running
    before = len(fmu.messages)
    fmu.set({**inputs(fmu.t), "body.y": Y0 - SPEED * fmu.t - 10 * COARSE_DX})
    assert fmu.do_step(H) == 1  # fmi2Warning
    warnings = [m for m in fmu.messages[before:] if m.startswith("[Warning] logStatusWarning")]
    assert warnings and "the body jumps there" in warnings[0], fmu.messages[before:]
    assert fmu.get("penetration")[0] == pytest.approx(expected[0][1] + 10 * COARSE_DX, abs=1e-9)
    assert_restores_and_continues(fmu, saved, expected)


def test_a_body_pushed_through_the_floor_is_refused_with_a_message(running):
    fmu, saved, expected = running
    fmu.set({**inputs(fmu.t), "body.y": 0.01})
    assert_refused(fmu, lambda: fmu.do_step(H), 3, "through the floor")
    assert_restores_and_continues(fmu, saved, expected)


def test_a_body_driven_into_the_floor_within_a_step_is_refused_with_a_message(fmu_path):
    fmu = PlungeFMU(fmu_path, name="into the floor")
    try:
        fmu.initialize({"numerics.dx": COARSE_DX, "numerics.threads": 1}, {"body.x": 0.5, "body.y": 0.08})
        saved = fmu.save()
        fmu.set({"body.x": 0.5, "body.y": 0.08, "body.vx": 0.0, "body.vy": -5.0})
        assert_refused(fmu, lambda: fmu.do_step(0.01), 3, "reached the floor")
        fmu.restore(saved)
        fmu.set({"body.x": 0.5, "body.y": 0.08, "body.vx": 0.0, "body.vy": 0.0})
        assert fmu.do_step(0.01) == 0
    finally:
        fmu.close()


@pytest.mark.parametrize("h", [0.0, -0.001, math.nan])
def test_zero_negative_or_undefined_communication_steps_are_refused_with_a_message(running, h):
    fmu, saved, expected = running
    fmu.set(inputs(fmu.t))
    assert_refused(fmu, lambda: fmu.call("doStep", fmu.t, h), 3, "communicationStepSize", "positive and finite")
    assert_restores_and_continues(fmu, saved, expected)


HUGE_STEP = """
import sys
sys.path.insert(0, {package!r})
from plunge import FMUError, Fluid
fmu = Fluid({fmu!r})
fmu.call("setupExperiment", None, 0.0, 0.01)
fmu.call("enterInitializationMode")
fmu.set({{"numerics.dx": {dx!r}, "numerics.threads": 1}})
fmu.call("exitInitializationMode")
try:
    fmu.do_step(1e6)
    print("accepted")
except FMUError as e:
    print("refused", e.status, e)
"""


def test_a_huge_communication_step_past_the_stop_time_is_refused_with_a_message(fmu_path):
    script = HUGE_STEP.format(package=str(ROOT / "python"), fmu=str(fmu_path), dx=COARSE_DX)
    try:
        run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=5)
    except subprocess.TimeoutExpired:
        pytest.fail("fmi2DoStep(0, 1e6) with stopTime 0.01 s was still computing after 5 s")
    assert run.stdout.startswith("refused 3") and "stop" in run.stdout, run.stdout + run.stderr


@pytest.mark.parametrize("name,value", [("numerics.dx", 0.01), ("body.radius", 0.05), ("scene", "other.toml"),
                                        ("numerics.threads", 2)])
def test_setting_a_parameter_after_initialization_is_refused_with_a_message(running, name, value):
    fmu, saved, expected = running
    assert_refused(fmu, lambda: fmu.set({name: value}), 3, name, "before fmi2ExitInitializationMode")
    assert_restores_and_continues(fmu, saved, expected)


@pytest.mark.parametrize("call", ["getReal", "setReal"])
def test_an_unknown_value_reference_is_refused_with_a_message(running, call):
    fmu, saved, expected = running
    args = ([9999],) if call == "getReal" else ([9999], [1.0])
    assert_refused(fmu, lambda: fmu.call(call, *args), 3, "no variable has value reference 9999")
    assert_restores_and_continues(fmu, saved, expected)


def test_a_scene_file_that_does_not_parse_is_refused_with_a_message(fmu_path, tmp_path):
    bad = tmp_path / "bad scene.toml"
    bad.write_text("[basin\nwidth = 1.0\n")
    fmu = PlungeFMU(fmu_path, name="bad scene")
    try:
        fmu.call("setupExperiment", None, 0.0)
        fmu.call("enterInitializationMode")
        saved = fmu.save()
        fmu.set({"scene": str(bad), "numerics.dx": COARSE_DX})
        assert_refused(fmu, lambda: fmu.call("exitInitializationMode"), 3, str(bad), "not valid TOML")
        fmu.restore(saved)
        fmu.set({"scene": "", "numerics.dx": COARSE_DX, "numerics.threads": 1})
        fmu.call("exitInitializationMode")
        assert fmu.do_step(H) == 0
        assert fmu.get("numerics.dx")[0] == COARSE_DX
    finally:
        fmu.close()
