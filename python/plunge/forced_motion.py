"""Forced motion: the body follows a prescribed trajectory and the FMU reports the fluid's response."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

from .fluid import FMUError, Fluid

FORCED_OUTPUTS = ["force_mean.y", "force.y", "force_mean.x", "penetration", "added_mass", "wall.left.force",
                  "wall.right.force"]


@dataclass
class ForcedMotionResult:
    """A forced-motion run: `columns` (t, y, vy, then one per output with '.' as '_'; one entry per
    communication step, at its end), why it stopped, and its wall time (s)."""

    columns: dict = field(default_factory=dict)
    stop_reason: str = "completed"
    wall_time: float = 0.0

    def __getitem__(self, name):
        """The column `name`."""
        return self.columns[name]

    def to_dataframe(self):
        """The columns as a pandas DataFrame (needs pandas)."""
        import pandas

        return pandas.DataFrame(self.columns)


def forced_motion(trajectory: Callable[[float], tuple], t_end: float, dx: float, h: float, threads: int = 0,
                  fmu=None, x: float = 0.5, parameters: dict | None = None,
                  outputs: Sequence[str] = FORCED_OUTPUTS) -> ForcedMotionResult:
    """Drives the FMU along `trajectory(t) -> (y, vy, ay)` (the centre's height, m, velocity, m/s, and
    acceleration over the step, m/s², at x fixed) over [0, t_end] in steps of h. `fmu` is the FMU's path
    (default `fmu_path()`); `parameters` further FMU parameters. An FMU error ends the run with the error
    in `stop_reason`."""
    fluid = Fluid(fmu, name="forced motion")
    rows = {k: [] for k in ["t", "y", "vy", *[o.replace(".", "_") for o in outputs]]}
    stop = "completed"
    started = time.perf_counter()
    try:
        y, vy, ay = trajectory(0.0)
        fluid.initialize({"numerics.dx": dx, "numerics.threads": threads, **(parameters or {})},
                         {"body.x": x, "body.y": y, "body.vx": 0.0, "body.vy": vy})
        for n in range(round(t_end / h)):
            t = n * h
            y, vy, ay = trajectory(t)
            fluid.set_kinematics((x, y), (0.0, vy), (0.0, ay))
            fluid.do_step(h)
            values = fluid.get(*outputs)
            y_end, vy_end, _ = trajectory((n + 1) * h)
            rows["t"].append((n + 1) * h)
            rows["y"].append(y_end)
            rows["vy"].append(vy_end)
            for name, value in zip(outputs, values):
                rows[name.replace(".", "_")].append(value)
    except FMUError as e:
        stop = f"FMU error at t = {fluid.t:.4f} s: {e}"
    finally:
        fluid.close()
    columns = {k: np.array(v) for k, v in rows.items()}
    return ForcedMotionResult(columns, stop, time.perf_counter() - started)
