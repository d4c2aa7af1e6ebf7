"""The plunge FMU as a Python object: `Fluid`, one FMU instance through fmpy's low-level FMU2Slave.

The FMU is the fluid. Each communication step it takes the cylinder's kinematics over the step
(position, velocity and a constant acceleration: x + v s + a s²/2) and returns the fluid's force on the
cylinder, the wall loads and the run-up. Variables are addressed by the names of the FMU's
modelDescription.xml (`body.y`, `force_mean.y`, `numerics.dx`, ...).
"""

from __future__ import annotations

import itertools
import os
import shutil
import tempfile
from contextlib import contextmanager
from ctypes import byref
from pathlib import Path
from typing import Iterator, Sequence

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException, calloc, free
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)

STATUS_NAMES = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"]
PACKAGED_FMU = Path(__file__).resolve().parent / "plunge.fmu"
# In a checkout (python/plunge/ imported from the source tree): the FMU `plunge fmu` writes.
CHECKOUT_FMU = Path(__file__).resolve().parents[2] / "target" / "fmu" / "plunge.fmu"

# The outputs a coupling reads after every step.
COUPLING_OUTPUTS = ["force_mean.x", "force_mean.y", "force.x", "force.y", "added_mass", "penetration",
                    "wall.left.force", "wall.right.force", "runup.left", "runup.right"]


def fmu_path(given: str | os.PathLike | None = None) -> Path:
    """The plunge FMU to load: `given`, else $PLUNGE_FMU, else the `plunge.fmu` the installed package
    carries, else (running from a checkout) `target/fmu/plunge.fmu`.

    Raises FileNotFoundError, saying how to build the FMU, when none of these is a file."""
    if given is not None or os.environ.get("PLUNGE_FMU"):
        path = Path(given if given is not None else os.environ["PLUNGE_FMU"])
        if not path.is_file():
            raise FileNotFoundError(f"no FMU at {path}")
        return path
    for path in (PACKAGED_FMU, CHECKOUT_FMU):
        if path.is_file():
            return path
    raise FileNotFoundError(
        f"no plunge FMU: the package carries none at {PACKAGED_FMU} and there is none at {CHECKOUT_FMU}; "
        "install the wheel (scripts/build-wheel.sh), or build the FMU with `cargo build --release -p "
        "plunge-fmu -p plunge-cli && target/release/plunge fmu`, or set PLUNGE_FMU"
    )


_LISTENERS: dict = {}
_KEYS = itertools.count(1)
_DISPATCH = None  # the ctypes logger of every Fluid, alive for the process
_REGISTRATION = None  # the struct that hands _DISPATCH to fmpy's logger proxy
_CALLBACKS = None


def _dispatch(environment, instance_name, status, category, message):
    """The FMU's logger (through fmpy's proxy): the message to the Fluid whose componentEnvironment it carries."""
    listener = _LISTENERS.get(environment or 0)
    if listener is not None:
        listener._log(status, category, message)
    else:
        print(f"[{instance_name.decode() if instance_name else '?'}] {message.decode() if message else ''}")


def _claim_logger_proxy():
    """Makes this module's dispatcher the one target of fmpy's logger proxy again.

    The proxy (which reads the variadic message) keeps ONE global target, and every FMU2Slave
    instantiated with fmpy's default callbacks takes it over; so each Fluid call claims it back first,
    or the messages of its FMU would go to the other's logger (and a freed one would crash)."""
    global _DISPATCH, _REGISTRATION
    from fmpy.logging import addLoggerProxy

    if _DISPATCH is None:
        _DISPATCH = fmi2CallbackLoggerTYPE(_dispatch)
        _REGISTRATION = fmi2CallbackFunctions()
    _REGISTRATION.logger = _DISPATCH
    addLoggerProxy(byref(_REGISTRATION))  # sets _REGISTRATION.logger to the proxy


def _shared_callbacks():
    """The callbacks every Fluid uses (the proxied logger, fmpy's allocator), built once per process.

    Each instance gets its own struct with these functions and its own componentEnvironment, which the
    FMU hands back with every message: the dispatcher routes the message to that instance."""
    global _CALLBACKS
    if _CALLBACKS is None:
        _claim_logger_proxy()
        callbacks = fmi2CallbackFunctions()
        callbacks.logger = _REGISTRATION.logger
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        _CALLBACKS = callbacks
    return _CALLBACKS


class FMUError(RuntimeError):
    """An FMI call returned Error or Fatal; `messages` holds what the FMU logged, `function` the call and
    `status` its fmi2Status."""

    def __init__(self, function: str, status: int, messages: list[str]):
        text = "; ".join(messages[-3:]) or "(no log message)"
        super().__init__(f"{function} returned {STATUS_NAMES[status] if status < 6 else status}: {text}")
        self.function, self.status, self.messages = function, status, messages


class SavedState:
    """A state of a `Fluid` taken by `Fluid.saved_state()`: `restore()` rewinds the fluid to it (the time
    and step count included), as often as needed, while the `with` block lasts."""

    def __init__(self, fluid: "Fluid", saved):
        self.fluid, self.saved = fluid, saved

    def restore(self) -> None:
        """Puts the fluid back into this state (fmi2SetFMUstate)."""
        self.fluid.restore(self.saved)


class Fluid:
    """One instance of the plunge FMU: parameters and kinematics in, forces out, by variable name.

    `Fluid(path)` loads the FMU (default `fmu_path()`), extracts it to a temporary folder and
    instantiates it; `initialize(parameters, inputs)` sets the parameters (`numerics.dx`, `body.radius`,
    ...) and the initial kinematics; then per communication step `set_kinematics(...)`, `do_step(h)` and
    `outputs()` (or `get(...)`). `with fluid.saved_state() as state: ... state.restore()` rolls a step
    back. Messages the FMU logs are collected in `messages`; an Error or Fatal status raises `FMUError`.
    Use it as a context manager, or call `close()`, to free the instance and its folder."""

    def __init__(self, path: str | os.PathLike | None = None, name: str = "plunge", echo_log: bool = False):
        self.path = fmu_path(path)
        self.model_description = read_model_description(str(self.path))
        self.variables = {v.name: v for v in self.model_description.modelVariables}
        self.unzipdir = Path(tempfile.mkdtemp(prefix="plunge-fmu-"))
        extract(str(self.path), unzipdir=str(self.unzipdir))
        self.messages: list[str] = []
        self.statuses: list[int] = []
        self.echo_log = echo_log

        # fmpy's logger proxy keeps ONE global target (see _claim_logger_proxy): a per-instance ctypes
        # callback registered there would dangle once this object is gone, so one module-level
        # dispatcher is registered; each instance has its own componentEnvironment.
        shared = _shared_callbacks()
        self._key = next(_KEYS)
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = shared.logger
        self.callbacks.allocateMemory = shared.allocateMemory
        self.callbacks.freeMemory = shared.freeMemory
        self.callbacks.componentEnvironment = self._key
        _LISTENERS[self._key] = self
        self.fmu = FMU2Slave(
            guid=self.model_description.guid,
            unzipDirectory=str(self.unzipdir),
            modelIdentifier=self.model_description.coSimulation.modelIdentifier,
            instanceName=name,
        )
        _claim_logger_proxy()
        self.fmu.instantiate(callbacks=self.callbacks, loggingOn=True)
        self.t = 0.0
        self.steps = 0

    def __enter__(self) -> "Fluid":
        """The fluid itself; it is closed at the end of the block."""
        return self

    def __exit__(self, *exc) -> None:
        """Closes the fluid."""
        self.close()

    @property
    def parameter_names(self) -> list[str]:
        """The names of the FMU's parameters (scene keys such as `numerics.dx`, and `scene`)."""
        return [n for n, v in self.variables.items() if v.causality == "parameter"]

    def _log(self, status: int, category: bytes, message: bytes):
        """Collects a message of this instance's FMU."""
        text = f"[{STATUS_NAMES[status] if status < 6 else status}] {category.decode()}: {message.decode()}"
        self.messages.append(text)
        self.statuses.append(status)
        if self.echo_log:
            print(text)

    def call(self, function: str, *args):
        """Calls an FMU2Slave method by name; an Error/Fatal status raises FMUError with the log messages."""
        before = len(self.messages)
        _claim_logger_proxy()
        try:
            return getattr(self.fmu, function)(*args)
        except FMICallException as e:
            raise FMUError(function, e.status, self.messages[before:]) from None

    def initialize(self, parameters: dict | None = None, inputs: dict | None = None,
                   start_time: float = 0.0) -> "Fluid":
        """setupExperiment, then the parameters and inputs set in initialization mode, then
        exitInitializationMode (where the FMU builds its particles and checks the scene)."""
        self.call("setupExperiment", None, start_time)
        self.call("enterInitializationMode")
        self.set({**(parameters or {}), **(inputs or {})})
        self.call("exitInitializationMode")
        self.t = start_time
        self.steps = 0
        return self

    def set(self, values: dict) -> None:
        """Sets variables by name, each with the setter of its type; an unknown name raises KeyError."""
        for name, value in values.items():
            v = self.variables.get(name)
            if v is None:
                raise KeyError(f"the plunge FMU has no variable {name!r}")
            if v.type == "Real":
                self.call("setReal", [v.valueReference], [float(value)])
            elif v.type == "Integer":
                self.call("setInteger", [v.valueReference], [int(value)])
            elif v.type == "String":
                self.call("setString", [v.valueReference], [str(value)])
            elif v.type == "Boolean":
                self.call("setBoolean", [v.valueReference], [bool(value)])
            else:
                raise ValueError(f"{name}: type {v.type}")

    def set_kinematics(self, position: Sequence[float], velocity: Sequence[float],
                       acceleration: Sequence[float] = (0.0, 0.0)) -> None:
        """The body's centre (m), velocity (m/s) and its constant acceleration (m/s²) over the next step."""
        self.set({"body.x": position[0], "body.y": position[1], "body.vx": velocity[0],
                  "body.vy": velocity[1], "body.ax": acceleration[0], "body.ay": acceleration[1]})

    def get(self, *names: str) -> list[float]:
        """The values of Real variables, by name, in the order given."""
        return self.call("getReal", [self.variables[n].valueReference for n in names])

    def outputs(self, names: Sequence[str] = COUPLING_OUTPUTS) -> dict[str, float]:
        """The outputs after the last step (forces in N/m, run-up in m, added mass in kg/m), by name."""
        return dict(zip(names, self.get(*names)))

    def force_acceleration_derivative(self) -> np.ndarray:
        """J[i, j] = ∂force_mean_i/∂a_j (i, j over x, y) by fmi2GetDirectionalDerivative: −M, the added-mass
        matrix the FMU measured at the end of the last step (zero before the first)."""
        unknowns = [self.variables[n].valueReference for n in ("force_mean.x", "force_mean.y")]
        knowns = [self.variables[n].valueReference for n in ("body.ax", "body.ay")]
        columns = [self.call("getDirectionalDerivative", unknowns, [k], [1.0]) for k in knowns]
        return np.array(columns, dtype=float).T

    def get_integer(self, name: str) -> int:
        """The value of an Integer variable."""
        return self.call("getInteger", [self.variables[name].valueReference])[0]

    def do_step(self, h: float) -> int:
        """fmi2DoStep of length h from the current time; returns the status (0 OK or 1 Warning)."""
        before = len(self.statuses)
        self.call("doStep", self.t, h)
        self.steps += 1
        self.t = self.t + h
        return max(self.statuses[before:], default=0)

    def save(self):
        """The present state (fmi2GetFMUstate) with the time and step count; free it with `free_state`."""
        return self.call("getFMUstate"), self.t, self.steps

    def restore(self, saved) -> None:
        """Rewinds to a state of `save()`."""
        state, self.t, self.steps = saved
        self.call("setFMUstate", state)

    def free_state(self, saved) -> None:
        """Frees a state of `save()` (fmi2FreeFMUstate)."""
        self.call("freeFMUstate", saved[0])

    @contextmanager
    def saved_state(self) -> Iterator[SavedState]:
        """Saves the present state for the `with` block (its `restore()` rewinds to it) and frees it at
        the end of the block."""
        saved = self.save()
        try:
            yield SavedState(self, saved)
        except BaseException:
            try:  # after an FMU error, freeing may fail too: the first error is the one to report
                self.free_state(saved)
            except FMUError:
                pass
            raise
        self.free_state(saved)

    def close(self) -> None:
        """Terminates and frees the instance and removes its extracted folder."""
        _claim_logger_proxy()
        try:
            self.fmu.terminate()
        except Exception:
            pass
        try:
            self.fmu.freeInstance()
        finally:
            _LISTENERS.pop(self._key, None)
            shutil.rmtree(self.unzipdir, ignore_errors=True)
