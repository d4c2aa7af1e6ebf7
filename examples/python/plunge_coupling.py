"""Shared pieces of the coupling examples: the plunge FMU through fmpy's low-level API, an external
rigid body with two translational degrees of freedom, the three coupling schemes, the body's energy
budget, CSV output and plots.

The FMU is the fluid: it takes the cylinder's kinematics over each communication step (position,
velocity and a constant acceleration: x + v s + a s²/2) and returns the fluid's force on it. The body
is integrated here, on the master's side, with the same constant acceleration, so the trajectory the
FMU was given and the one the body followed are the same and no position input ever jumps.

Schemes (`free_fall.py --scheme`):
- explicit: a_n = F_{n-1}/m + g, the force of the last step (staggered, Gauss-Seidel);
- added-mass: (m + m_a) a_n = F_{n-1} + m_a a_{n-1} + m g, with m_a from the FMU's `added_mass` output
  (1.5 × its largest value over the last 10 steps: see FreeFallCase.added_mass_window);
- implicit: per step, fixed-point iterations on a_n with rollback (fmi2GetFMUstate/fmi2SetFMUstate)
  and Aitken relaxation (one factor per axis), until |F(a_n)/m + g − a_n| <= rtol · max(|a_n|, g).
F is `force_mean` (the impulse of the FMU's sub-steps over the step divided by h), so the momentum the
body receives is the one the fluid gave.
"""

from __future__ import annotations

import csv
import math
import itertools
import os
import shutil
import tempfile
import time
from ctypes import byref
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.fmi1 import calloc, free

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_FMU = ROOT / "target" / "fmu" / "plunge.fmu"
WATER_DENSITY = 1000.0
GRAVITY = 9.81
SCHEMES = ("explicit", "added-mass", "implicit")
STATUS_NAMES = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"]


def fmu_file(given: str | None = None) -> Path:
    """The FMU to load: `given`, else $PLUNGE_FMU, else target/fmu/plunge.fmu."""
    path = Path(given or os.environ.get("PLUNGE_FMU") or DEFAULT_FMU)
    if not path.is_file():
        raise SystemExit(
            f"no FMU at {path}: build it with `cargo build --release -p plunge-fmu -p plunge-cli && "
            f"target/release/plunge fmu`, or pass --fmu PATH"
        )
    return path


_LISTENERS: dict = {}
_KEYS = itertools.count(1)
_CALLBACKS = None


def _dispatch(environment, instance_name, status, category, message):
    listener = _LISTENERS.get(environment or 0)
    if listener is not None:
        listener._log(status, category, message)
    else:
        print(f"[{instance_name.decode() if instance_name else '?'}] {message.decode() if message else ''}")


def _shared_callbacks():
    """The callbacks every PlungeFMU uses, built and registered with fmpy's logger proxy once per process."""
    global _CALLBACKS
    if _CALLBACKS is None:
        from fmpy.logging import addLoggerProxy

        callbacks = fmi2CallbackFunctions()
        callbacks.logger = fmi2CallbackLoggerTYPE(_dispatch)
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(callbacks))
        _CALLBACKS = (callbacks, _dispatch)
    return _CALLBACKS[0]


class FMUError(RuntimeError):
    """An FMI call returned Error or Fatal; `messages` holds what the FMU logged."""

    def __init__(self, function: str, status: int, messages: list[str]):
        text = "; ".join(messages[-3:]) or "(no log message)"
        super().__init__(f"{function} returned {STATUS_NAMES[status] if status < 6 else status}: {text}")
        self.function, self.status, self.messages = function, status, messages


class PlungeFMU:
    """One instance of the plunge FMU, variables by name, log messages collected in `messages`."""

    def __init__(self, path: Path | str, name: str = "plunge", echo_log: bool = False):
        self.path = Path(path)
        self.model_description = read_model_description(str(self.path))
        self.variables = {v.name: v for v in self.model_description.modelVariables}
        self.unzipdir = Path(tempfile.mkdtemp(prefix="plunge-fmu-"))
        extract(str(self.path), unzipdir=str(self.unzipdir))
        self.messages: list[str] = []
        self.statuses: list[int] = []
        self.echo_log = echo_log

        # fmpy's logger proxy (which reads the variadic message) keeps ONE global target: a per-instance
        # ctypes callback registered there would dangle once this object is gone, and the next FMU that
        # logs through the proxy would call freed memory. So one module-level dispatcher is registered
        # once; each instance gets its own callbacks struct with that (proxied) logger and its own
        # componentEnvironment, which the FMU hands back with every message.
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
        self.fmu.instantiate(callbacks=self.callbacks, loggingOn=True)
        self.t = 0.0
        self.steps = 0

    def _log(self, status: int, category: bytes, message: bytes):
        text = f"[{STATUS_NAMES[status] if status < 6 else status}] {category.decode()}: {message.decode()}"
        self.messages.append(text)
        self.statuses.append(status)
        if self.echo_log:
            print(text)

    def call(self, function: str, *args):
        """Calls an FMU2Slave method; an Error/Fatal status raises FMUError with the log messages."""
        before = len(self.messages)
        try:
            return getattr(self.fmu, function)(*args)
        except FMICallException as e:
            raise FMUError(function, e.status, self.messages[before:]) from None

    def initialize(self, parameters: dict | None = None, inputs: dict | None = None, start_time: float = 0.0):
        self.call("setupExperiment", None, start_time)
        self.call("enterInitializationMode")
        self.set({**(parameters or {}), **(inputs or {})})
        self.call("exitInitializationMode")
        self.t = start_time
        self.steps = 0
        return self

    def set(self, values: dict):
        for name, value in values.items():
            v = self.variables[name]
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

    def get(self, *names) -> list[float]:
        return self.call("getReal", [self.variables[n].valueReference for n in names])

    def get_integer(self, name: str) -> int:
        return self.call("getInteger", [self.variables[name].valueReference])[0]

    def do_step(self, h: float) -> int:
        """fmi2DoStep from the current time; returns the status (OK or Warning)."""
        before = len(self.statuses)
        self.call("doStep", self.t, h)
        self.steps += 1
        self.t = self.t + h
        return max(self.statuses[before:], default=0)

    def save(self):
        return self.call("getFMUstate"), self.t, self.steps

    def restore(self, saved):
        state, self.t, self.steps = saved
        self.call("setFMUstate", state)

    def free_state(self, saved):
        self.call("freeFMUstate", saved[0])

    def close(self):
        try:
            self.fmu.terminate()
        except Exception:
            pass
        try:
            self.fmu.freeInstance()
        finally:
            _LISTENERS.pop(self._key, None)
            shutil.rmtree(self.unzipdir, ignore_errors=True)


# ----- the external rigid body and the coupling schemes ------------------------------------------------


@dataclass
class FreeFallCase:
    """A free-falling cylinder coupled to the FMU. Times from the start of the run (t = 0)."""

    scheme: str = "implicit"
    density: float = 500.0  # body density, kg/m³ (density ratio m/(ρπr²) = density / 1000)
    radius: float = 0.055
    start: tuple = (0.5, 0.855)  # centre at t = 0, m
    velocity: tuple = (0.0, 0.0)  # at t = 0, m/s
    dx: float = 0.01
    h: float = 0.001  # communication step, s
    t_end: float = 0.65
    threads: int = 0
    rtol: float = 1e-3  # implicit: residual tolerance relative to max(|a|, g)
    max_iterations: int = 50
    omega_max: float = 1.0
    # m_a = factor × the largest `added_mass` of the last N steps. A high m_a only damps (the error factor
    # (m_a,true − m_a)/(m + m_a) stays in (−1, 1)); one low by more than m + m_a diverges, and the FMU's
    # estimate jumps from step to step while the cylinder crosses the surface.
    added_mass_window: int = 10
    added_mass_factor: float = 1.5
    basin_width: float = 1.0
    water_depth: float = 0.3
    clearance: float | None = None  # stop cleanly before the gap to the floor/a wall falls below this (default dx/2)
    dt_max: float | None = None  # numerics.dt_max for the FMU (default: the scene's)
    label: str = ""

    @property
    def mass(self) -> float:
        return self.density * math.pi * self.radius**2


@dataclass
class CouplingResult:
    case: FreeFallCase
    columns: dict = field(default_factory=dict)  # name -> np.ndarray, one entry per communication point
    stop_reason: str = "completed"
    completed: bool = True  # reached t_end, or stopped cleanly at contact
    wall_time: float = 0.0
    fmu_steps: int = 0  # fmi2DoStep calls, iterations included
    messages: list = field(default_factory=list)
    jumps: list = field(default_factory=list)  # implicit: steps accepted on a closed bracket (force jump)
    nonconverged: list = field(default_factory=list)  # implicit: (t, [(a_y, F_y, residual) per iteration]) of steps that hit max_iterations

    def __getitem__(self, name):
        return self.columns[name]


OUTPUTS = ["force_mean.x", "force_mean.y", "force.x", "force.y", "added_mass", "penetration",
           "wall.left.force", "wall.right.force", "runup.left", "runup.right"]
COLUMNS = ["t", "x", "y", "vx", "vy", "ax", "ay", "force_x", "force_y", "force_end_x", "force_end_y",
           "added_mass", "penetration", "wall_left_force", "wall_right_force", "runup_left", "runup_right",
           "iterations", "residual", "external_x", "external_y", "energy", "fluid_work", "external_work",
           "energy_drift"]


def _aitken(omega, r_prev, r, omega_start, omega_max):
    """Aitken's Δ² update of the relaxation factors (Küttler & Wall 2008), one per axis: the horizontal and
    vertical added masses differ (near the surface by a large factor), and one factor for both makes the
    axis it does not fit diverge.

    The response F(a)/m + g − a decreases with a (slope −(1 + m_a/m)), so a sound factor lies in (0, 1];
    outside, the secant saw noise and the factor restarts from m/(m + m_a)."""
    d = r - r_prev
    new = omega.copy()
    for i in range(len(r)):
        if d[i] != 0.0:
            new[i] = -omega[i] * r_prev[i] / d[i]
        if not (0.0 < new[i] <= omega_max):
            new[i] = omega_start
    return new


def run_free_fall(case: FreeFallCase, fmu_path=None, progress=None, fmu: PlungeFMU | None = None,
                  external=None) -> CouplingResult:
    """Couples a free rigid cylinder (mass, gravity, the FMU's force) with the FMU over [0, t_end].

    `external(t, position, velocity) -> (fx, fy)`, if given, is a further force on the body (an actuator),
    evaluated at the start of each step and held over it."""
    if case.scheme not in SCHEMES:
        raise ValueError(f"scheme {case.scheme!r}: one of {', '.join(SCHEMES)}")
    m = case.mass
    g = np.array([0.0, -GRAVITY])
    own = fmu is None
    if own:
        fmu = PlungeFMU(fmu_file(fmu_path), name=f"free fall {case.scheme}")
    clearance = case.dx / 2 if case.clearance is None else case.clearance
    p = np.array(case.start, dtype=float)
    v = np.array(case.velocity, dtype=float)
    parameters = {"numerics.dx": case.dx, "body.radius": case.radius, "numerics.threads": case.threads,
                  "basin.width": case.basin_width, "basin.water_depth": case.water_depth}
    if case.dt_max is not None:
        parameters["numerics.dt_max"] = case.dt_max
    result = CouplingResult(case=case)
    rows = {c: [] for c in COLUMNS}
    F_prev = np.zeros(2)  # force_mean of the last step (zero before the first: the body starts in air or
    a_prev = g.copy()     # at rest in hydrostatic water, see below)
    m_a = 0.0
    recent_added_mass = []
    energy0 = 0.5 * m * float(v @ v) + m * GRAVITY * p[1]
    work = 0.0
    external_work = 0.0
    u = np.zeros(2)
    started = time.perf_counter()
    try:
        fmu.initialize(parameters, {"body.x": p[0], "body.y": p[1], "body.vx": v[0], "body.vy": v[1],
                                    "body.ax": 0.0, "body.ay": 0.0})
        out = dict(zip(OUTPUTS, fmu.get(*OUTPUTS)))
        if out["penetration"] > 0:
            # Starting in the water: the force at rest (buoyancy) is the best 'last force' there is.
            F_prev = np.array([out["force.x"], out["force.y"]])
        if external is not None:
            u = np.asarray(external(0.0, p.copy(), v.copy()), dtype=float)
        a_prev = (F_prev + u) / m + g

        def record(t, a, out, iterations, residual):
            energy = 0.5 * m * float(v @ v) + m * GRAVITY * p[1]
            for name, value in [("t", t), ("x", p[0]), ("y", p[1]), ("vx", v[0]), ("vy", v[1]), ("ax", a[0]),
                                ("ay", a[1]), ("force_x", out["force_mean.x"]), ("force_y", out["force_mean.y"]),
                                ("force_end_x", out["force.x"]), ("force_end_y", out["force.y"]),
                                ("added_mass", out["added_mass"]), ("penetration", out["penetration"]),
                                ("wall_left_force", out["wall.left.force"]),
                                ("wall_right_force", out["wall.right.force"]), ("runup_left", out["runup.left"]),
                                ("runup_right", out["runup.right"]), ("iterations", iterations),
                                ("residual", residual), ("external_x", u[0]), ("external_y", u[1]),
                                ("energy", energy - energy0), ("fluid_work", work), ("external_work", external_work),
                                ("energy_drift", energy - energy0 - work - external_work)]:
                rows[name].append(value)

        def step_with(acc):
            """One FMU step from the body's state (p, v) with acceleration `acc`; its outputs and force_mean."""
            fmu.set({"body.x": p[0], "body.y": p[1], "body.vx": v[0], "body.vy": v[1],
                     "body.ax": acc[0], "body.ay": acc[1]})
            fmu.do_step(case.h)
            result.fmu_steps += 1
            step_out = dict(zip(OUTPUTS, fmu.get(*OUTPUTS)))
            return step_out, np.array([step_out["force_mean.x"], step_out["force_mean.y"]])

        out0 = {**out, "force_mean.x": F_prev[0], "force_mean.y": F_prev[1]}
        record(0.0, a_prev, out0, 0, 0.0)
        n_steps = round(case.t_end / case.h)
        v_guard = 5.0 * (math.hypot(*case.velocity) + math.sqrt(2 * GRAVITY * max(case.start[1], 0.1)) + 1.0)
        for n in range(n_steps):
            t = n * case.h
            h = case.h
            if external is not None:
                u = np.asarray(external(t, p.copy(), v.copy()), dtype=float)
            if case.scheme == "explicit":
                a = (F_prev + u) / m + g
            else:
                a = (F_prev + u + m_a * a_prev + m * g) / (m + m_a)
            # Contact: stop cleanly before the step that would bring the cylinder within `clearance` of the
            # floor or a wall (the FMU refuses a cylinder through them).
            end = p + v * h + 0.5 * a * h * h
            gaps = {"floor": end[1] - case.radius, "left wall": end[0] - case.radius,
                    "right wall": case.basin_width - end[0] - case.radius}
            wall, gap = min(gaps.items(), key=lambda kv: kv[1])
            if gap < clearance:
                result.stop_reason = f"{wall} contact at t = {t:.4f} s (gap would fall below {clearance:.4f} m); stopped"
                break
            iterations, residual = 1, 0.0
            if case.scheme == "implicit":
                saved = fmu.save()
                omega_start = min(case.omega_max, m / (m + m_a))
                omega = np.array([omega_start, omega_start])
                r_prev = None
                history = []
                best = None
                # Per axis, the accelerations known to be too low (residual > 0) and too high (< 0): the
                # Aitken step is kept inside, and where the force jumps (particles entering or leaving the
                # body's support) the bracket closes on the jump instead of the residual vanishing.
                low, high = np.full(2, -np.inf), np.full(2, np.inf)
                for k in range(case.max_iterations):
                    out, F = step_with(a)
                    r = (F + u) / m + g - a
                    residual = float(np.linalg.norm(r)) / max(float(np.linalg.norm(a)), GRAVITY)
                    iterations = k + 1
                    history.append((float(a[1]), float(F[1]), residual))
                    if best is None or residual < best[0]:
                        best = (residual, a.copy())
                    if residual <= case.rtol:
                        break
                    scale = case.rtol * max(float(np.linalg.norm(a)), GRAVITY)
                    low = np.where(r > 0, np.maximum(low, a), low)
                    high = np.where(r <= 0, np.minimum(high, a), high)
                    if np.all((np.abs(r) <= scale) | (high - low <= scale)):
                        result.jumps.append(t)
                        break
                    if k == case.max_iterations - 1:
                        result.nonconverged.append((t, history))
                        # Not converged: redo the step with the iterate of the smallest residual.
                        fmu.restore(saved)
                        a = best[1]
                        out, F = step_with(a)
                        residual = best[0]
                        break
                    if r_prev is not None:
                        omega = _aitken(omega, r_prev, r, omega_start, case.omega_max)
                    proposal = a + omega * r
                    outside = (proposal <= low) | (proposal >= high)
                    bracketed = np.isfinite(low) & np.isfinite(high)
                    a = np.where(outside & bracketed, 0.5 * (low + high), proposal)
                    r_prev = r
                    fmu.restore(saved)
                fmu.free_state(saved)
            else:
                out, F = step_with(a)
                # Newton's law residual of the step (the lag of the partitioned schemes).
                residual = float(np.linalg.norm((F + u) / m + g - a)) / max(float(np.linalg.norm(a)), GRAVITY)
            step = v * h + 0.5 * a * h * h
            work += float(F @ step)  # the fluid's work, with the impulse-mean force over the step
            external_work += float(u @ step)
            p = p + step
            v = v + a * h
            recent_added_mass = (recent_added_mass + [max(out["added_mass"], 0.0)])[-max(1, case.added_mass_window):]
            F_prev, a_prev, m_a = F, a, case.added_mass_factor * max(recent_added_mass)
            record((n + 1) * h, a, out, iterations, residual)
            if not (np.all(np.isfinite(p)) and np.all(np.isfinite(v)) and np.all(np.isfinite(F))):
                result.stop_reason, result.completed = f"non-finite state at t = {(n + 1) * h:.4f} s", False
                break
            if float(np.linalg.norm(v)) > v_guard:
                result.stop_reason = f"diverged at t = {(n + 1) * h:.4f} s: speed {np.linalg.norm(v):.3g} m/s"
                result.completed = False
                break
            if progress:
                progress(n + 1, n_steps)
    except FMUError as e:
        result.stop_reason, result.completed = f"FMU error at t = {fmu.t:.4f} s: {e}", False
    finally:
        result.wall_time = time.perf_counter() - started
        result.messages = list(fmu.messages)
        if own:
            fmu.close()
    result.columns = {c: np.array(rows[c], dtype=float) for c in COLUMNS}
    return result


def energy_reference(result: CouplingResult) -> float:
    """The energy scale of the budget: the body's largest kinetic energy, or m g r, whichever is larger."""
    m = result.case.mass
    speed2 = result["vx"] ** 2 + result["vy"] ** 2
    return max(0.5 * m * float(speed2.max(initial=0.0)), m * GRAVITY * result.case.radius)


def energy_drift(result: CouplingResult) -> float:
    """max |E(t) − E(0) − W_fluid(t)| over the run, relative to `energy_reference`."""
    drift = result["energy_drift"]
    if drift.size == 0:
        return float("nan")
    return float(np.abs(drift).max()) / energy_reference(result)


# ----- output --------------------------------------------------------------------------------------------


def write_csv(path: Path | str, columns: dict, header_comment: str | None = None):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    names = list(columns)
    with open(path, "w", newline="") as f:
        if header_comment:
            for line in header_comment.splitlines():
                f.write(f"# {line}\n")
        w = csv.writer(f)
        w.writerow(names)
        for row in zip(*(columns[n] for n in names)):
            w.writerow([f"{x:.9g}" if isinstance(x, (float, np.floating)) else x for x in row])


def read_csv(path: Path | str) -> dict:
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    reader = csv.DictReader(lines)
    rows = list(reader)
    return {k: np.array([float(r[k]) for r in rows]) for k in reader.fieldnames}


def pyplot():
    """matplotlib.pyplot with a file-only backend, or None when matplotlib is not installed."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        return plt
    except ImportError:
        return None


def monolithic_run(density: float, dx: float, t_end: float, out: Path, plunge: Path | None = None,
                   threads: int = 0, extra_sets=()) -> dict:
    """The solver's own free-fall (`plunge run scenes/seed_rhoNNN.toml`, body motion `free`, implicit added
    mass inside the solver) of the reference scene with the given body density; returns timeseries.csv."""
    import subprocess

    plunge = plunge or Path(os.environ.get("PLUNGE_CLI", ROOT / "target" / "release" / "plunge"))
    scene = ROOT / "scenes" / "seed_rho500.toml"
    csv_path = out / "timeseries.csv"
    command = [str(plunge), "run", str(scene), "--out", str(out), "--no-plots", "--no-snapshots",
               "--set", f"body.density={density!r}", "--set", f"numerics.dx={dx!r}",
               "--set", f"run.t_end={t_end!r}", "--set", "run.output_interval=0.001",
               "--set", "run.picture_times=[]", "--set", f"numerics.threads={threads}",
               # Sub-steps landing on every 1 ms, as the FMU's do at a 1 ms communication step: the
               # difference to a coupled run is then the coupling's alone.
               "--set", "run.step_to_outputs=true"]
    for extra in extra_sets:
        command += ["--set", extra]
    subprocess.run(command, check=True, capture_output=True, text=True)
    return read_csv(csv_path)


def compare_penetration(coupled: CouplingResult, mono: dict, contact_time: float, window: float) -> dict:
    """Penetration difference coupled − monolithic at the coupled run's communication points, from
    release up to contact_time + window (monolithic values interpolated linearly in t)."""
    t = coupled["t"]
    upto = contact_time + window
    keep = t <= upto + 1e-12
    tm, pm = mono["t"], mono["penetration"]
    # Monolithic output can repeat t = 0 (initial row and first output): keep strictly increasing times.
    order = np.concatenate([[True], np.diff(tm) > 0])
    ref = np.interp(t[keep], tm[order], pm[order])
    diff = coupled["penetration"][keep] - ref
    wet = (coupled["penetration"][keep] > 0) | (ref > 0)
    return {"t": t[keep], "coupled": coupled["penetration"][keep], "monolithic": ref, "difference": diff,
            "max_abs": float(np.abs(diff).max(initial=0.0)),
            "max_abs_wet": float(np.abs(diff[wet]).max(initial=0.0)), "until": float(min(upto, t[-1]))}
