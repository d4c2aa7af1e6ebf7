"""`drop(...)`: the reference problem's free fall of a cylinder into the basin, coupled with the FMU, and
its plot."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .coupling import CouplingResult, FreeFallCase, run_free_fall
from .tables import pyplot

# The keys of a drop besides the FMU's parameters, with their defaults (the reference problem).
DROP_DEFAULTS = {"scheme": "implicit", "density": 500.0, "drop_height": 0.5, "dx": 0.01, "t_end": 0.65,
                 "h": 0.001, "x": None, "threads": 0, "rtol": 1e-3, "max_iterations": 50}
# FMU parameters that the master's body and basin also use: they go to FreeFallCase fields.
_CASE_FIELDS = {"body.radius": "radius", "basin.width": "basin_width", "basin.water_depth": "water_depth",
                "numerics.dx": "dx", "numerics.dt_max": "dt_max", "numerics.threads": "threads"}


def drop_case(**keys) -> FreeFallCase:
    """The FreeFallCase of a drop: `density` (kg/m³), `drop_height` (m from the still water to the body's
    bottom at release, from rest), `dx` (m), `scheme`, `t_end` (s), `h` (communication step, s), `x`
    (release abscissa, default mid-basin), `threads`, `rtol`, `max_iterations`, and FMU parameters by their
    dotted names (`fluid.viscosity`, `body.radius`, `basin.water_depth`, ...)."""
    values = {**DROP_DEFAULTS, **{k: v for k, v in keys.items() if "." not in k and k != "scene"}}
    unknown = sorted(set(values) - set(DROP_DEFAULTS))
    if unknown:
        raise KeyError(f"unknown drop key {unknown[0]!r}: one of {', '.join(DROP_DEFAULTS)} or an FMU parameter")
    fields: dict = {}
    parameters: dict = {}
    for name, value in keys.items():
        if "." in name or name == "scene":
            if name in _CASE_FIELDS:
                fields[_CASE_FIELDS[name]] = value
            else:
                parameters[name] = value
    case = FreeFallCase(scheme=values["scheme"], density=float(values["density"]), dx=float(values["dx"]),
                        h=float(values["h"]), t_end=float(values["t_end"]), threads=int(values["threads"]),
                        rtol=float(values["rtol"]), max_iterations=int(values["max_iterations"]),
                        parameters=parameters)
    for name, value in fields.items():
        setattr(case, name, int(value) if name == "threads" else float(value))
    x = case.basin_width / 2 if values["x"] is None else float(values["x"])
    case.start = (x, case.water_depth + case.radius + float(values["drop_height"]))
    return case


def contact_time(drop_height: float) -> float:
    """When the bottom of a body released from rest `drop_height` above the still water reaches it, s."""
    return math.sqrt(2.0 * max(drop_height, 0.0) / 9.81)


def drop(density: float = 500.0, dx: float = 0.01, drop_height: float = 0.5, t_end: float = 0.65,
         scheme: str = "implicit", h: float = 0.001, fmu=None, progress=None, **keys) -> CouplingResult:
    """Drops the cylinder (r = 0.055 m unless `body.radius` is given) from rest with its bottom
    `drop_height` above the still water of the reference basin, coupled with the FMU by `scheme`
    (explicit, added-mass or implicit) at communication step h, over [0, t_end]; returns the run's columns
    (numpy arrays; `.to_dataframe()` for pandas). Further keys as for `drop_case`."""
    case = drop_case(density=density, dx=dx, drop_height=drop_height, t_end=t_end, scheme=scheme, h=h, **keys)
    return run_free_fall(case, fmu, progress=progress)


def plot_drop(result: CouplingResult, path: str | Path) -> bool:
    """Penetration, fluid force, wall loads and run-up of a drop against time, as a PNG; False without
    matplotlib."""
    plt = pyplot()
    if plt is None:
        return False
    c, t = result.case, result["t"]
    fig, ax = plt.subplots(4, 1, figsize=(8, 10), sharex=True)
    ax[0].plot(t, result["penetration"])
    ax[0].set_ylabel("penetration [m]")
    ax[0].set_title(f"drop, density {c.density:g} kg/m³, dx = {c.dx:g} m, h = {c.h:g} s, {c.scheme}: "
                    f"{result.stop_reason}", fontsize=9)
    ax[1].plot(t, result["force_y"], label="vertical (force_mean.y)")
    ax[1].plot(t, result["force_x"], label="horizontal")
    ax[1].set_ylabel("fluid force [N/m]")
    ax[1].legend()
    ax[2].plot(t, result["wall_left_force"], label="left wall")
    ax[2].plot(t, result["wall_right_force"], label="right wall")
    ax[2].set_ylabel("wall load [N/m]")
    ax[2].legend()
    ax[3].plot(t, result["runup_left"], label="left wall")
    ax[3].plot(t, result["runup_right"], label="right wall")
    ax[3].set_ylabel("run-up [m above floor]")
    ax[3].set_xlabel("t from release [s]")
    ax[3].legend()
    for a in ax:
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return True


def drop_summary(result: CouplingResult) -> dict:
    """The figures of a drop: how it ended, its cost, and the maxima of force, wall load and run-up."""
    it = result["iterations"][1:]
    return {"scheme": result.case.scheme, "density": result.case.density, "dx": result.case.dx,
            "h": result.case.h, "t_end": result.case.t_end, "stop_reason": result.stop_reason,
            "completed": result.completed, "wall_time_s": round(result.wall_time, 3),
            "fmu_steps": result.fmu_steps,
            "max_abs_force_y": float(np.abs(result["force_y"]).max(initial=0.0)),
            "max_wall_load": float(max(result["wall_left_force"].max(initial=0.0),
                                       result["wall_right_force"].max(initial=0.0))),
            "max_runup": float(max(result["runup_left"].max(initial=0.0), result["runup_right"].max(initial=0.0))),
            "final_penetration": float(result["penetration"][-1]) if result["t"].size else float("nan"),
            "iterations_mean": float(it.mean()) if it.size else 0.0}
