"""The three coupling schemes of a free rigid cylinder with the plunge FMU, and the free-fall driver.

Each scheme is a class with one `step(t, h, external)`: it predicts the body's constant acceleration over
the step, steps the fluid with it, moves the body and returns what happened (`StepResult`).

- `ExplicitCoupling`: a_n = F_{n-1}/m + g, the force of the last step (staggered, Gauss-Seidel); unstable
  for a body lighter than the water;
- `AddedMassCoupling`: (m + m_a) a_n = F_{n-1} + m_a a_{n-1} + m g, with m_a from the FMU's `added_mass`
  output (1.5 × its largest value over the last 10 steps: see FreeFallCase.added_mass_window);
- `ImplicitCoupling`: per step, fixed-point iterations on a_n with rollback (fmi2GetFMUstate /
  fmi2SetFMUstate) and Aitken relaxation (one factor per axis), until |F(a_n)/m + g − a_n| <= rtol ·
  max(|a_n|, g).

F is `force_mean` (the impulse of the FMU's sub-steps over the step divided by h), so the momentum the body
receives is the one the fluid gave. `run_free_fall(FreeFallCase(...))` couples a whole drop and records
one row per communication point, with the body's energy budget.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .fluid import FMUError, Fluid
from .rigid_body import GRAVITY, BodyContact, RigidBody

WATER_DENSITY = 1000.0
SCHEMES = ("explicit", "added-mass", "implicit")


@dataclass
class StepResult:
    """One coupled step: the acceleration the body followed (m/s²), the FMU's outputs at the end of the
    step, the force used (force_mean, N/m), the fluid steps taken (implicit iterations), the relative
    Newton's-law residual and the body's displacement (m)."""

    acceleration: np.ndarray
    outputs: dict
    force: np.ndarray
    iterations: int
    residual: float
    displacement: np.ndarray


# Where a scheme takes its added mass from: the FMU's `added_mass` output, or the standard's directional
# derivative of the force by the acceleration (fmi2GetDirectionalDerivative), which any FMI master can ask.
ADDED_MASS_SOURCES = ("output", "derivative")


class CouplingScheme:
    """What the three schemes share: the fluid, the body, the last step's force and acceleration and the
    running added-mass estimate. `start(force, external)` sets the history at t = 0; `step(t, h, external)`
    advances fluid and body by h. `fmu_steps` counts fmi2DoStep calls (iterations included)."""

    name = ""

    def __init__(self, fluid: Fluid, body: RigidBody, added_mass_window: int = 10, added_mass_factor: float = 1.5,
                 added_mass_source: str = "output"):
        if added_mass_source not in ADDED_MASS_SOURCES:
            raise ValueError(f"added_mass_source {added_mass_source!r}: one of {', '.join(ADDED_MASS_SOURCES)}")
        self.fluid, self.body = fluid, body
        self.added_mass_window, self.added_mass_factor = added_mass_window, added_mass_factor
        self.added_mass_source = added_mass_source
        self.gravity = np.array([0.0, -GRAVITY])
        self.force = np.zeros(2)  # force_mean of the last step
        self.acceleration = self.gravity.copy()  # the body's acceleration over the last step
        self.added_mass = 0.0  # m_a of the next prediction, kg/m
        self._recent_added_mass: list[float] = []
        self.fmu_steps = 0

    def start(self, force: np.ndarray, external: np.ndarray | None = None) -> None:
        """The 'last force' at t = 0 (zero in air; at rest in the water, the buoyancy the FMU reports) and
        the acceleration it gives with the external force."""
        u = np.zeros(2) if external is None else external
        self.force = force
        self.acceleration = (force + u) / self.body.mass + self.gravity

    def predict(self, external: np.ndarray) -> np.ndarray:
        """The acceleration over the next step from the last step's force (the added-mass form)."""
        m, m_a = self.body.mass, self.added_mass
        return (self.force + external + m_a * self.acceleration + m * self.gravity) / (m + m_a)

    def fluid_step(self, acceleration: np.ndarray, h: float) -> tuple[dict, np.ndarray]:
        """One FMU step from the body's state with this acceleration; its outputs and force_mean."""
        self.fluid.set_kinematics(self.body.position, self.body.velocity, acceleration)
        self.fluid.do_step(h)
        self.fmu_steps += 1
        out = self.fluid.outputs()
        return out, np.array([out["force_mean.x"], out["force_mean.y"]])

    def solve(self, a: np.ndarray, external: np.ndarray, h: float, t: float):
        """The step with the predicted acceleration: (a, outputs, force, iterations, residual)."""
        out, force = self.fluid_step(a, h)
        # Newton's law residual of the step (the lag of the partitioned schemes).
        residual = float(np.linalg.norm((force + external) / self.body.mass + self.gravity - a)) / max(
            float(np.linalg.norm(a)), GRAVITY)
        return a, out, force, 1, residual

    def step(self, t: float, h: float, external: np.ndarray | None = None) -> StepResult:
        """Advances fluid and body from t to t + h with `external` (a further force on the body, N/m)
        held over the step. Raises BodyContact, before stepping the fluid, when the step would bring the
        body within its clearance of the floor or a wall; FMUError when the FMU refuses the step."""
        u = np.zeros(2) if external is None else external
        a = self.predict(u)
        self.body.check_clearance(a, h, t)
        a, out, force, iterations, residual = self.solve(a, u, h, t)
        displacement = self.body.advance(a, h)
        window = max(1, self.added_mass_window)
        if self.added_mass_source == "derivative":
            # The standard's Jacobian alone: ∂force_mean.y/∂body.ay = −M_yy.
            measured = -self.fluid.force_acceleration_derivative()[1, 1]
        else:
            measured = out["added_mass"]
        self._recent_added_mass = (self._recent_added_mass + [max(measured, 0.0)])[-window:]
        self.force, self.acceleration = force, a
        self.added_mass = self.added_mass_factor * max(self._recent_added_mass)
        return StepResult(a, out, force, iterations, residual, displacement)


class ExplicitCoupling(CouplingScheme):
    """a_n = F_{n-1}/m + g: the force of the last step. Stable only for bodies clearly heavier than the
    water (docs/stability.md)."""

    name = "explicit"

    def predict(self, external: np.ndarray) -> np.ndarray:
        """a_n = F_{n-1}/m + g."""
        return (self.force + external) / self.body.mass + self.gravity


class AddedMassCoupling(CouplingScheme):
    """(m + m_a) a_n = F_{n-1} + m_a a_{n-1} + m g: the last force, with the FMU's added-mass estimate
    moved to the left-hand side; stable at every density ratio tried (0.1 to 7.8)."""

    name = "added-mass"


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


class ImplicitCoupling(CouplingScheme):
    """Fixed-point iterations on the step's acceleration with rollback and Aitken relaxation, until
    Newton's law holds to `rtol` (relative to max(|a|, g)) or the residual's sign change brackets a force
    jump (`jumps`: the step times accepted so; the body then follows the force of the last iterate);
    `max_iterations` without either redoes the step with the best iterate (`nonconverged`: (t, [(a_y, F_y,
    residual) per iteration]))."""

    name = "implicit"

    def __init__(self, fluid: Fluid, body: RigidBody, rtol: float = 1e-3, max_iterations: int = 50,
                 omega_max: float = 1.0, **kw):
        super().__init__(fluid, body, **kw)
        self.rtol, self.max_iterations, self.omega_max = rtol, max_iterations, omega_max
        self.jumps: list[float] = []
        self.nonconverged: list = []

    def solve(self, a, external, h, t):
        """Iterates the step to Newton's law (see the class), rolling the fluid back between iterates."""
        m, m_a, g, u = self.body.mass, self.added_mass, self.gravity, external
        with self.fluid.saved_state() as saved:
            omega_start = min(self.omega_max, m / (m + m_a))
            omega = np.array([omega_start, omega_start])
            r_prev = None
            history = []
            best = None
            # Per axis, the accelerations known to be too low (residual > 0) and too high (< 0): the
            # Aitken step is kept inside, and where the force jumps (particles entering or leaving the
            # body's support) the bracket closes on the jump instead of the residual vanishing.
            low, high = np.full(2, -np.inf), np.full(2, np.inf)
            for k in range(self.max_iterations):
                out, F = self.fluid_step(a, h)
                r = (F + u) / m + g - a
                residual = float(np.linalg.norm(r)) / max(float(np.linalg.norm(a)), GRAVITY)
                iterations = k + 1
                history.append((float(a[1]), float(F[1]), residual))
                if best is None or residual < best[0]:
                    best = (residual, a.copy())
                if residual <= self.rtol:
                    break
                scale = self.rtol * max(float(np.linalg.norm(a)), GRAVITY)
                low = np.where(r > 0, np.maximum(low, a), low)
                high = np.where(r <= 0, np.minimum(high, a), high)
                if np.all((np.abs(r) <= scale) | (high - low <= scale)):
                    # No acceleration satisfies Newton's law: the force jumps inside the bracket (the
                    # water separating from the body or particles entering its support). The body takes
                    # the acceleration of the force the fluid gave, so it receives exactly that impulse
                    # and that work; the fluid moved the body with `a`, which differs by less than the
                    # bracket, and the next step starts it from the body's own state.
                    self.jumps.append(t)
                    a = (F + u) / m + g
                    break
                if k == self.max_iterations - 1:
                    self.nonconverged.append((t, history))
                    # Not converged: redo the step with the iterate of the smallest residual.
                    saved.restore()
                    a = best[1]
                    out, F = self.fluid_step(a, h)
                    residual = best[0]
                    break
                if r_prev is not None:
                    omega = _aitken(omega, r_prev, r, omega_start, self.omega_max)
                proposal = a + omega * r
                outside = (proposal <= low) | (proposal >= high)
                bracketed = np.isfinite(low) & np.isfinite(high)
                a = np.where(outside & bracketed, 0.5 * (low + high), proposal)
                r_prev = r
                saved.restore()
        return a, out, F, iterations, residual


SCHEME_CLASSES = {c.name: c for c in (ExplicitCoupling, AddedMassCoupling, ImplicitCoupling)}


def make_scheme(name: str, fluid: Fluid, body: RigidBody, **options) -> CouplingScheme:
    """The scheme called `name` (one of SCHEMES); ImplicitCoupling takes rtol, max_iterations, omega_max,
    every scheme added_mass_window, added_mass_factor and added_mass_source."""
    if name not in SCHEME_CLASSES:
        raise ValueError(f"scheme {name!r}: one of {', '.join(SCHEMES)}")
    cls = SCHEME_CLASSES[name]
    if cls is not ImplicitCoupling:
        options = {k: v for k, v in options.items() if k not in ("rtol", "max_iterations", "omega_max")}
    return cls(fluid, body, **options)


# ----- the free-fall driver -------------------------------------------------------------------------------


@dataclass
class FreeFallCase:
    """A free-falling cylinder coupled to the FMU. Times from the start of the run (t = 0).

    `parameters` are further FMU parameters (scene keys such as `fluid.viscosity`) set at initialization."""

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
    added_mass_source: str = "output"  # or "derivative": −∂force_mean.y/∂body.ay from fmi2GetDirectionalDerivative
    basin_width: float = 1.0
    water_depth: float = 0.3
    clearance: float | None = None  # stop cleanly before the gap to the floor/a wall falls below this (default dx/2)
    dt_max: float | None = None  # numerics.dt_max for the FMU (default: the scene's)
    label: str = ""
    parameters: dict = field(default_factory=dict)

    @property
    def mass(self) -> float:
        """The body's mass per metre of span, kg/m."""
        return self.density * math.pi * self.radius**2

    def fmu_parameters(self) -> dict:
        """The FMU parameters of the case."""
        parameters = {"numerics.dx": self.dx, "body.radius": self.radius, "numerics.threads": self.threads,
                      "basin.width": self.basin_width, "basin.water_depth": self.water_depth}
        if self.dt_max is not None:
            parameters["numerics.dt_max"] = self.dt_max
        parameters.update(self.parameters)
        return parameters


@dataclass
class CouplingResult:
    """A coupled run: `columns` (name -> numpy array, one entry per communication point: see COLUMNS),
    why it stopped, its wall time and FMU step count, the FMU's log, and the implicit scheme's jumps and
    non-converged steps. `result["y"]` is `result.columns["y"]`."""

    case: FreeFallCase
    columns: dict = field(default_factory=dict)  # name -> np.ndarray, one entry per communication point
    stop_reason: str = "completed"
    completed: bool = True  # reached t_end, or stopped cleanly at contact
    wall_time: float = 0.0
    fmu_steps: int = 0  # fmi2DoStep calls, iterations included
    messages: list = field(default_factory=list)
    jumps: list = field(default_factory=list)  # implicit: steps accepted on a closed bracket (force jump)
    # implicit: (t, [(a_y, F_y, residual) per iteration]) of the steps that hit max_iterations
    nonconverged: list = field(default_factory=list)

    def __getitem__(self, name):
        """The column `name`."""
        return self.columns[name]

    def to_dataframe(self):
        """The columns as a pandas DataFrame (needs pandas)."""
        import pandas

        return pandas.DataFrame(self.columns)


COLUMNS = ["t", "x", "y", "vx", "vy", "ax", "ay", "force_x", "force_y", "force_end_x", "force_end_y",
           "added_mass", "penetration", "wall_left_force", "wall_right_force", "runup_left", "runup_right",
           "iterations", "residual", "external_x", "external_y", "energy", "fluid_work", "external_work",
           "energy_drift"]

ExternalForce = Callable[[float, np.ndarray, np.ndarray], tuple]


class _Recorder:
    """The rows of a coupled run and the body's energy budget."""

    def __init__(self, body: RigidBody):
        self.body = body
        self.rows = {c: [] for c in COLUMNS}
        self.energy0 = body.energy()
        self.work = 0.0
        self.external_work = 0.0

    def record(self, t, a, out, iterations, residual, u):
        """Appends the row of time t (the body as it is now, the step's outputs)."""
        energy = self.body.energy()
        p, v = self.body.position, self.body.velocity
        for name, value in [("t", t), ("x", p[0]), ("y", p[1]), ("vx", v[0]), ("vy", v[1]), ("ax", a[0]),
                            ("ay", a[1]), ("force_x", out["force_mean.x"]), ("force_y", out["force_mean.y"]),
                            ("force_end_x", out["force.x"]), ("force_end_y", out["force.y"]),
                            ("added_mass", out["added_mass"]), ("penetration", out["penetration"]),
                            ("wall_left_force", out["wall.left.force"]),
                            ("wall_right_force", out["wall.right.force"]), ("runup_left", out["runup.left"]),
                            ("runup_right", out["runup.right"]), ("iterations", iterations),
                            ("residual", residual), ("external_x", u[0]), ("external_y", u[1]),
                            ("energy", energy - self.energy0), ("fluid_work", self.work),
                            ("external_work", self.external_work),
                            ("energy_drift", energy - self.energy0 - self.work - self.external_work)]:
            self.rows[name].append(value)


def run_free_fall(case: FreeFallCase, fmu_path=None, progress: Callable[[int, int], None] | None = None,
                  fmu: Fluid | None = None, external: ExternalForce | None = None) -> CouplingResult:
    """Couples a free rigid cylinder (mass, gravity, the FMU's force) with the FMU over [0, t_end].

    `fmu_path` is the FMU (default `fmu_path()`), or `fmu` an instantiated Fluid (then left open).
    `external(t, position, velocity) -> (fx, fy)`, if given, is a further force on the body (an actuator),
    evaluated at the start of each step and held over it. `progress(n, total)` is called after each step.
    An FMU error ends the run with `completed = False` and the error in `stop_reason`."""
    if case.scheme not in SCHEMES:
        raise ValueError(f"scheme {case.scheme!r}: one of {', '.join(SCHEMES)}")
    own = fmu is None
    if own:
        fmu = Fluid(fmu_path, name=f"free fall {case.scheme}")
    clearance = case.dx / 2 if case.clearance is None else case.clearance
    body = RigidBody.from_density(case.density, case.radius, case.start, case.velocity, case.basin_width, clearance)
    scheme = make_scheme(case.scheme, fmu, body, rtol=case.rtol, max_iterations=case.max_iterations,
                         omega_max=case.omega_max, added_mass_window=case.added_mass_window,
                         added_mass_factor=case.added_mass_factor, added_mass_source=case.added_mass_source)
    result = CouplingResult(case=case)
    recorder = _Recorder(body)
    u = np.zeros(2)
    started = time.perf_counter()
    try:
        p, v = body.position, body.velocity
        fmu.initialize(case.fmu_parameters(), {"body.x": p[0], "body.y": p[1], "body.vx": v[0], "body.vy": v[1],
                                               "body.ax": 0.0, "body.ay": 0.0})
        out = fmu.outputs()
        force0 = np.zeros(2)  # zero before the first step: the body starts in air, or (below) in the water
        if out["penetration"] > 0:
            # Starting in the water: the force at rest (buoyancy) is the best 'last force' there is.
            force0 = np.array([out["force.x"], out["force.y"]])
        if external is not None:
            u = np.asarray(external(0.0, body.position.copy(), body.velocity.copy()), dtype=float)
        scheme.start(force0, u)
        out0 = {**out, "force_mean.x": force0[0], "force_mean.y": force0[1]}
        recorder.record(0.0, scheme.acceleration, out0, 0, 0.0, u)
        n_steps = round(case.t_end / case.h)
        v_guard = 5.0 * (math.hypot(*case.velocity) + math.sqrt(2 * GRAVITY * max(case.start[1], 0.1)) + 1.0)
        for n in range(n_steps):
            t = n * case.h
            if external is not None:
                u = np.asarray(external(t, body.position.copy(), body.velocity.copy()), dtype=float)
            try:
                step = scheme.step(t, case.h, u)
            except BodyContact as contact:
                result.stop_reason = str(contact)
                break
            recorder.work += float(step.force @ step.displacement)  # the fluid's work, impulse-mean force
            recorder.external_work += float(u @ step.displacement)
            recorder.record((n + 1) * case.h, step.acceleration, step.outputs, step.iterations, step.residual, u)
            p, v, F = body.position, body.velocity, step.force
            if not (np.all(np.isfinite(p)) and np.all(np.isfinite(v)) and np.all(np.isfinite(F))):
                result.stop_reason, result.completed = f"non-finite state at t = {(n + 1) * case.h:.4f} s", False
                break
            if float(np.linalg.norm(v)) > v_guard:
                result.stop_reason = f"diverged at t = {(n + 1) * case.h:.4f} s: speed {np.linalg.norm(v):.3g} m/s"
                result.completed = False
                break
            if progress:
                progress(n + 1, n_steps)
    except FMUError as e:
        result.stop_reason, result.completed = f"FMU error at t = {fmu.t:.4f} s: {e}", False
    finally:
        result.wall_time = time.perf_counter() - started
        result.messages = list(fmu.messages)
        result.fmu_steps = scheme.fmu_steps
        if isinstance(scheme, ImplicitCoupling):
            result.jumps, result.nonconverged = scheme.jumps, scheme.nonconverged
        if own:
            fmu.close()
    result.columns = {c: np.array(recorder.rows[c], dtype=float) for c in COLUMNS}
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
