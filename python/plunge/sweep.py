"""Sweeps: a table of drops run as Dask tasks, one FMU instance per task, resumable.

`sweep(cases, out=DIR)` validates every case (each key known, each value physical, the FMU initialised
with the case's parameters), then runs the cases not yet written on a Dask cluster: a
`dask.distributed.LocalCluster` of `workers` processes by default, the scheduler at `scheduler`
(`tcp://host:8786`) or a `client` given. Each case writes `DIR/timeseries/<id>.csv` and then
`DIR/cases/<id>.json` (its table row), each atomically (a temporary file renamed), `<id>` a hash of the
case's keys: a rerun skips the cases whose row is written, a task re-run after its worker died rewrites
the same two files, and the table is read from one file per case, so no case is lost or counted twice.
The table goes to `DIR/table.csv` and `DIR/table.parquet`, a plot of it to `DIR/summary.png`.
On a cluster of several machines, DIR must be a folder every worker can write (a shared file system).
"""

from __future__ import annotations

import hashlib
import itertools
import json
import logging
import math
import os
import socket
import time
import uuid
from pathlib import Path
from typing import Callable, Iterable, Sequence

import numpy as np

from .coupling import SCHEMES, CouplingResult, run_free_fall
from .drop import DROP_DEFAULTS, contact_time, drop_case
from .fluid import FMUError, Fluid
from .tables import csv_text, pyplot, write_atomically

# Penetration columns of the table: at these times after the bottom reaches the still water, s.
PENETRATION_TIMES = (0.02, 0.05, 0.1)
# Keys of a case besides the FMU's parameters; the sweep runs each case on one thread by default.
SWEEP_DEFAULTS = {**DROP_DEFAULTS, "threads": 1}
METRICS = ["completed", "stop_reason", "t_reached", "max_force_y", "max_force", "max_wall_load", "max_runup",
           "final_penetration", "wall_time_s", "fmu_steps"]


class SweepError(ValueError):
    """A sweep that cannot start: a case with an unknown key or a non-physical value, or a scheduler that
    cannot be reached. Raised before any case runs; the message names the case and the key."""


def grid(**axes) -> list[dict]:
    """Every combination of the values given per key (a scalar is one value), in the order of the keys:
    `grid(density=[250, 500], dx=0.02, scheme=["added-mass", "implicit"])` is 4 cases."""
    names = list(axes)
    values = [v if isinstance(v, (list, tuple, np.ndarray)) else [v] for v in axes.values()]
    return [dict(zip(names, combination)) for combination in itertools.product(*values)]


def _normal(value):
    """A number as a float (booleans kept), anything else as it is."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, float, np.integer, np.floating)):
        return float(value)
    return value


def case_keys(case: dict) -> dict:
    """The case with every default filled in and numbers as floats (what its id is computed from)."""
    full = {**SWEEP_DEFAULTS, **case}
    return {k: _normal(v) for k, v in sorted(full.items())}


def case_id(case: dict) -> str:
    """A stable id of the case: 16 hex digits of the SHA-256 of its keys with the defaults filled in."""
    text = json.dumps(case_keys(case), sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _describe(index: int, case: dict) -> str:
    """'case N (key=value, ...)' for messages."""
    return f"case {index} ({', '.join(f'{k}={v}' for k, v in case.items())})"


def _check_values(case: dict) -> None:
    """Raises ValueError naming the key of a non-physical value of the master's keys."""
    full = {**SWEEP_DEFAULTS, **case}
    if full["scheme"] not in SCHEMES:
        raise ValueError(f"scheme {full['scheme']!r} is not one of {', '.join(SCHEMES)}")
    for key, low, strict in [("density", 0.0, True), ("dx", 0.0, True), ("t_end", 0.0, True), ("h", 0.0, True),
                             ("drop_height", 0.0, False), ("rtol", 0.0, True)]:
        value = full[key]
        if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
            raise ValueError(f"{key} = {value!r} is not a number")
        if not math.isfinite(value) or value < low or (strict and value == low):
            raise ValueError(f"{key} = {value!r} must be {'positive' if strict else 'zero or positive'} and finite")
    if full["h"] > full["t_end"]:
        raise ValueError(f"h = {full['h']!r} is longer than t_end = {full['t_end']!r}")
    for key in ("threads", "max_iterations"):
        if int(full[key]) != full[key] or full[key] < (0 if key == "threads" else 1):
            raise ValueError(f"{key} = {full[key]!r} must be a whole number, at least {0 if key == 'threads' else 1}")


def validate_cases(cases: Sequence[dict], fmu=None) -> None:
    """Checks every case before any runs: each key a case key (SWEEP_DEFAULTS) or a parameter of the FMU,
    each value physical, and the FMU initialised with the case's parameters and starting kinematics (it
    checks the scene as `plunge check` does: the spacing against the radius, the body inside the basin,
    ...). Raises SweepError naming the case and the key."""
    with Fluid(fmu, name="sweep check") as probe:
        parameters = set(probe.parameter_names)
    for index, case in enumerate(cases):
        for key in case:
            if key not in SWEEP_DEFAULTS and key not in parameters:
                raise SweepError(f"{_describe(index, case)}: unknown scene key {key!r}; the keys are "
                                 f"{', '.join(SWEEP_DEFAULTS)} and the FMU parameters {', '.join(sorted(parameters))}")
        try:
            _check_values(case)
            free_fall = drop_case(**{**SWEEP_DEFAULTS, **case})
        except (ValueError, KeyError, TypeError) as e:
            raise SweepError(f"{_describe(index, case)}: {e}") from None
        with Fluid(fmu, name="sweep check") as fluid:
            p = free_fall.start
            try:
                fluid.initialize(free_fall.fmu_parameters(), {"body.x": p[0], "body.y": p[1], "body.vx": 0.0,
                                                             "body.vy": 0.0})
            except (FMUError, ValueError) as e:
                raise SweepError(f"{_describe(index, case)}: the FMU refuses it: {e}") from None


def case_row(case: dict, identifier: str, result: CouplingResult, times: Sequence[float] = PENETRATION_TIMES) -> dict:
    """The table row of a run: the case's keys, how it ended, the maxima of force (N/m), wall load (N/m)
    and run-up (m above the floor), the penetration (m) at `times` after contact (NaN past the run's end),
    and its cost (wall time, FMU steps)."""
    full = {**SWEEP_DEFAULTS, **case}
    t = result["t"]
    row = {"case_id": identifier, **{k: _normal(v) for k, v in full.items() if k != "x" or v is not None}}
    empty = t.size == 0
    row.update({
        "completed": bool(result.completed), "stop_reason": result.stop_reason,
        "t_reached": float(t[-1]) if not empty else 0.0,
        "max_force_y": float(np.abs(result["force_y"]).max(initial=0.0)),
        "max_force": float(np.hypot(result["force_x"], result["force_y"]).max(initial=0.0)),
        "max_wall_load": float(max(result["wall_left_force"].max(initial=0.0),
                                   result["wall_right_force"].max(initial=0.0))),
        "max_runup": float(max(result["runup_left"].max(initial=0.0), result["runup_right"].max(initial=0.0))),
        "final_penetration": float(result["penetration"][-1]) if not empty else float("nan"),
    })
    contact = contact_time(float(full["drop_height"]))
    for dt in times:
        at = contact + dt
        inside = not empty and at <= t[-1] + 1e-12
        row[f"penetration_{1000 * dt:g}ms"] = float(np.interp(at, t, result["penetration"])) if inside else float("nan")
    row["wall_time_s"] = float(result.wall_time)
    row["fmu_steps"] = int(result.fmu_steps)
    return row


def run_case(case: dict, out: str, fmu=None, times: Sequence[float] = PENETRATION_TIMES) -> dict:
    """Runs one case (one FMU instance) and writes its time series and then its row, each atomically;
    returns the row. This is the task a sweep hands to Dask."""
    identifier = case_id(case)
    result = run_free_fall(drop_case(**{**SWEEP_DEFAULTS, **case}), fmu)
    out = Path(out)
    header = f"plunge sweep case {identifier}: {json.dumps(case_keys(case))}\nstop: {result.stop_reason}"
    write_atomically(out / "timeseries" / f"{identifier}.csv", csv_text(result.columns, header))
    row = case_row(case, identifier, result, times)
    record = {"case_id": identifier, "case": case_keys(case), "row": row,
              "host": socket.gethostname(), "pid": os.getpid()}
    write_atomically(out / "cases" / f"{identifier}.json", json.dumps(record, indent=1) + "\n")
    return row


def _written(out: Path, identifier: str, case: dict) -> dict | None:
    """The row of a case already written in `out`, or None."""
    path = out / "cases" / f"{identifier}.json"
    try:
        record = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return record["row"] if record.get("case") == case_keys(case) else None


def _remove_temporaries(out: Path) -> None:
    """Temporary files of writes that were killed half-way (a worker or a sweep that died)."""
    for folder in ("cases", "timeseries"):
        for path in (out / folder).glob(".*.tmp"):
            path.unlink(missing_ok=True)


def connect(scheduler: str | None = None, workers: int = 2, timeout: float = 10.0):
    """A dask.distributed Client: to the scheduler at `scheduler` (e.g. tcp://host:8786), or to a new
    LocalCluster of `workers` single-threaded processes; returns (client, cluster or None). Raises
    SweepError naming the address when it cannot be reached."""
    from dask.distributed import Client, LocalCluster

    if scheduler:
        try:
            return Client(scheduler, timeout=f"{timeout}s"), None
        except (OSError, TimeoutError, ValueError) as e:
            raise SweepError(f"cannot reach the Dask scheduler at {scheduler!r}: {e}") from None
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=logging.ERROR)
    return Client(cluster), cluster


def sweep(cases: Iterable[dict], out: str | os.PathLike = "out/sweep", client=None, scheduler: str | None = None,
          workers: int = 2, fmu=None, times: Sequence[float] = PENETRATION_TIMES, as_frame: bool = True,
          log: Callable[[str], None] | None = print, connect_timeout: float = 10.0):
    """Runs a table of drops (each case a dict of `drop_case` keys: density, drop_height, dx, scheme,
    t_end, h, ... and FMU parameters such as `fluid.viscosity`; `grid(...)` makes one) and returns the
    table, one row per case in the order given: a pandas DataFrame, or with `as_frame=False` a dict of
    numpy arrays.

    `client` is a dask.distributed Client to run on; else `scheduler` a scheduler address (given up on
    after `connect_timeout` s); else a LocalCluster of `workers` processes is started (and closed at the
    end); a script that starts one needs the `if __name__ == "__main__":` guard of multiprocessing.
    `scheduler="serial"` runs the cases one after another in this process, without Dask. Every case is
    validated first (SweepError); the cases already written in `out` are skipped. `fmu` is the FMU's path as the workers see it
    (default: each worker's `fmu_path()`). See the module's documentation for the files written."""
    cases = [dict(c) for c in (cases.to_dict("records") if hasattr(cases, "to_dict") else cases)]
    log = log or (lambda message: None)
    if not cases:
        raise SweepError("no cases")
    validate_cases(cases, fmu)
    identifiers = [case_id(c) for c in cases]
    first = {}
    for index, identifier in enumerate(identifiers):
        if identifier in first:
            raise SweepError(f"{_describe(index, cases[index])} repeats case {first[identifier]}")
        first[identifier] = index
    own_client = client is None and scheduler not in (None, "serial")
    if own_client:
        client, _ = connect(scheduler, workers, connect_timeout)  # unreachable: SweepError, nothing ran
    try:
        return _sweep(cases, identifiers, Path(out), client, scheduler, workers, fmu, times, as_frame, log)
    finally:
        if own_client:
            client.close()


def _sweep(cases, identifiers, out, client, scheduler, workers, fmu, times, as_frame, log):
    """The sweep of validated cases (see `sweep`)."""
    (out / "cases").mkdir(parents=True, exist_ok=True)
    _remove_temporaries(out)
    todo = [(i, c) for i, c in zip(identifiers, cases) if _written(out, i, c) is None]
    log(f"{len(cases)} cases: {len(cases) - len(todo)} already written in {out}, {len(todo)} to run")
    started = time.perf_counter()
    if todo and (scheduler == "serial" or client == "serial"):
        for k, (identifier, case) in enumerate(todo):
            row = run_case(case, str(out), fmu, times)
            log(f"  [{k + 1}/{len(todo)}] {identifier} {row['stop_reason']}, {row['wall_time_s']:.1f} s")
    elif todo:
        _run_on_dask(todo, out, client, workers, fmu, times, log)
    if todo:
        log(f"ran {len(todo)} cases in {time.perf_counter() - started:.1f} s")
    _remove_temporaries(out)
    rows = []
    for identifier, case in zip(identifiers, cases):
        row = _written(out, identifier, case)
        if row is None:
            raise RuntimeError(f"case {identifier} has no row in {out / 'cases'} after the sweep")
        rows.append(row)
    return _write_table(rows, out, as_frame)


def _run_on_dask(todo, out, client, workers, fmu, times, log) -> None:
    """Submits one task per case and waits for them all; a task whose worker died is re-run by the
    scheduler on another worker."""
    from dask.distributed import as_completed

    cluster = None
    if client is None:
        client, cluster = connect(None, workers)
    try:
        sweep_key = uuid.uuid4().hex[:8]
        futures = [client.submit(run_case, case, str(out.resolve()), fmu, tuple(times), pure=False,
                                 key=f"plunge-case-{identifier}-{sweep_key}") for identifier, case in todo]
        for k, future in enumerate(as_completed(futures)):
            row = future.result()
            log(f"  [{k + 1}/{len(todo)}] {row['case_id']} {row['stop_reason']}, {row['wall_time_s']:.1f} s")
    finally:
        if cluster is not None:
            client.close()
            cluster.close()


def _write_table(rows: list[dict], out: Path, as_frame: bool):
    """table.csv, table.parquet and summary.png of the rows; returns the table."""
    import pandas

    table = pandas.DataFrame(rows)
    write_atomically(out / "table.csv", table.to_csv(index=False))
    write_atomically(out / "table.parquet", table.to_parquet(index=False))
    plot_sweep(table, out / "summary.png")
    if as_frame:
        return table
    return {name: table[name].to_numpy() for name in table.columns}


def plot_sweep(table, path: Path) -> bool:
    """The table's maxima and last penetration against body density, one line per scheme, drop height
    and dx; False without matplotlib."""
    plt = pyplot()
    if plt is None:
        return False
    penetration = [c for c in table.columns if c.startswith("penetration_")]
    panels = [("max_force_y", "max |vertical force| [N/m]"), ("max_wall_load", "max wall load [N/m]"),
              ("max_runup", "max run-up [m above floor]")]
    if penetration:
        panels.append((penetration[-1], f"{penetration[-1].replace('_', ' at ')} after contact [m]"))
    fig, axes = plt.subplots(2, 2, figsize=(11, 8.6))
    groups = [k for k in ("scheme", "drop_height", "dx") if k in table.columns]
    handles = []
    for ax, (column, label) in zip(axes.flat, panels):
        ax.set_xlabel("body density [kg/m³]")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        values = table[column].to_numpy(dtype=float)
        missing = int(np.count_nonzero(~np.isfinite(values)))
        if missing == len(values):
            # The quantity lies past t_end (or the run stopped before it) in every case.
            ax.text(0.5, 0.5, f"not reached in any case\n(it lies past t_end: {label})", ha="center",
                    va="center", transform=ax.transAxes, fontsize=10, color="0.3", wrap=True)
            ax.set_yticks([])
            continue
        for key, group in table.groupby(groups, sort=True):
            group = group.sort_values("density")
            line, = ax.plot(group["density"], group[column], "o-",
                            label=", ".join(f"{g} {v}" for g, v in zip(groups, key)))
            if ax is axes.flat[0]:
                handles.append(line)
        if missing:
            ax.set_title(f"not reached in {missing} of {len(values)} cases", fontsize=8, color="0.3")
    # One legend for all panels, below them, so that it covers no curve.
    if handles:
        fig.legend(handles=handles, loc="lower center", ncol=min(4, len(handles)), fontsize=7, frameon=False)
    fig.suptitle(f"plunge sweep: {len(table)} cases", fontsize=10)
    rows = (len(handles) + 3) // 4
    fig.tight_layout(rect=(0, 0.03 + 0.025 * rows, 1, 1))
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return True
