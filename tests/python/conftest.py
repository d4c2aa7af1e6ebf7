"""Fixtures of the FMU tests: the packaged FMU, its model description, and a low-level slave factory.

The FMU is `target/fmu/plunge.fmu`, rebuilt at the start of the session with
`cargo build --release -p plunge-fmu -p plunge-cli` and `target/release/plunge fmu`, unless PLUNGE_FMU
names an existing .fmu to test instead (then nothing is built); the FMI 3.0 FMU (`fmu3_path`) is
`target/fmu/plunge-fmi3.fmu`, packed from the same build, unless PLUNGE_FMU3 names one.
"""

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = Path(__file__).resolve().parents[2]
# The package `plunge` from the checkout (python/plunge), as the examples import it.
sys.path.insert(0, str(ROOT / "python"))
COARSE_DX = 0.018  # the default cylinder (r = 0.055 m) needs dx <= r / 3


def _build_fmu() -> Path:
    given = os.environ.get("PLUNGE_FMU")
    if given:
        path = Path(given)
        assert path.is_file(), f"PLUNGE_FMU={given} is not a file"
        return path
    subprocess.run(
        ["cargo", "build", "--release", "-p", "plunge-fmu", "-p", "plunge-cli"], cwd=ROOT, check=True
    )
    out = ROOT / "target" / "fmu" / "plunge.fmu"
    subprocess.run([str(ROOT / "target" / "release" / "plunge"), "fmu", "--out", str(out)], cwd=ROOT, check=True)
    return out


@pytest.fixture(scope="session")
def fmu_path() -> Path:
    return _build_fmu()


@pytest.fixture(scope="session")
def fmu3_path(fmu_path) -> Path:
    """The FMI 3.0 FMU, `target/fmu/plunge-fmi3.fmu` (`plunge fmu --fmi-version 3` of the same build), or
    the file PLUNGE_FMU3 names."""
    given = os.environ.get("PLUNGE_FMU3")
    if given:
        path = Path(given)
        assert path.is_file(), f"PLUNGE_FMU3={given} is not a file"
        return path
    out = ROOT / "target" / "fmu" / "plunge-fmi3.fmu"
    subprocess.run(
        [str(ROOT / "target" / "release" / "plunge"), "fmu", "--fmi-version", "3", "--out", str(out)],
        cwd=ROOT, check=True,
    )
    return out


@pytest.fixture(scope="session")
def model_description(fmu_path):
    return read_model_description(str(fmu_path))


@pytest.fixture(scope="session")
def vr(model_description):
    """Value reference by name."""
    return {v.name: v.valueReference for v in model_description.modelVariables}


@pytest.fixture(scope="session")
def unzipped(fmu_path, tmp_path_factory) -> Path:
    """The FMU extracted to a folder whose path contains a space (a %20 in the resource URI)."""
    folder = tmp_path_factory.mktemp("unzipped") / "plunge fmu with spaces"
    return Path(extract(str(fmu_path), unzipdir=str(folder)))


class Slave:
    """An FMU2Slave with the FMU's variables by name."""

    def __init__(self, unzipdir, model_description, vr, name):
        self.vr = vr
        self.fmu = FMU2Slave(
            guid=model_description.guid,
            unzipDirectory=str(unzipdir),
            modelIdentifier=model_description.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate(loggingOn=False)
        self.t = 0.0

    def initialize(self, parameters=None, inputs=None):
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        self.set({"numerics.dx": COARSE_DX, **(parameters or {}), **(inputs or {})})
        self.fmu.exitInitializationMode()
        return self

    def set(self, values):
        for name, value in values.items():
            if isinstance(value, int) and not isinstance(value, bool) and name == "numerics.threads":
                self.fmu.setInteger([self.vr[name]], [value])
            elif isinstance(value, str):
                self.fmu.setString([self.vr[name]], [value])
            else:
                self.fmu.setReal([self.vr[name]], [float(value)])

    def get(self, *names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def step(self, h, inputs=None):
        if inputs:
            self.set(inputs)
        self.fmu.doStep(currentCommunicationPoint=self.t, communicationStepSize=h)
        self.t += h

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


@pytest.fixture
def make_slave(unzipped, model_description, vr):
    slaves = []

    def make(name="plunge"):
        s = Slave(unzipped, model_description, vr, name)
        slaves.append(s)
        return s

    yield make
    for s in slaves:
        try:
            s.free()
        except Exception:
            pass


REAL_OUTPUTS = [
    "force.x", "force.y", "torque", "force.pressure.x", "force.pressure.y", "force.viscous.x",
    "force.viscous.y", "force_mean.x", "force_mean.y", "added_mass", "penetration", "wall.left.force",
    "wall.right.force", "runup.left", "runup.right", "solver.dt",
]


class Entry:
    """Constant-speed entry: the bottom starts `gap` above the still water (0.3 m) and moves down."""

    def __init__(self, speed=1.0, gap=0.004, x=0.5, radius=0.055):
        self.speed, self.x = speed, x
        self.y0 = 0.3 + radius + gap

    def inputs(self, t):
        # The time as a whole number of microseconds, so that 7 × 5 ms and 35 × 1 ms give the same input
        # bits (a master's summed time differs in the last bit, and the flow would follow that difference).
        t = round(t * 1e6) / 1e6
        return {"body.x": self.x, "body.y": self.y0 - self.speed * t, "body.vx": 0.0, "body.vy": -self.speed}
