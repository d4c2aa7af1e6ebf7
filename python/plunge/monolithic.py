"""The solver's own free fall (`plunge run`, body motion `free`, the added mass implicit inside the
pressure solve) beside a coupled run: the reference a coupling scheme is measured against."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np

from .coupling import CouplingResult
from .tables import read_csv

CHECKOUT_CLI = Path(__file__).resolve().parents[2] / "target" / "release" / "plunge"


def plunge_cli(given: str | os.PathLike | None = None) -> Path:
    """The `plunge` command-line program: `given`, else $PLUNGE_CLI, else a checkout's
    target/release/plunge, else `plunge` on PATH. The wheel does not carry it (cargo builds it)."""
    candidates = [given, os.environ.get("PLUNGE_CLI"), CHECKOUT_CLI, shutil.which("plunge")]
    for candidate in candidates:
        if candidate and Path(candidate).is_file():
            return Path(candidate)
    raise FileNotFoundError("no plunge program: build it with `cargo build --release -p plunge-cli` or set PLUNGE_CLI")


def monolithic_run(density: float, dx: float, t_end: float, out: Path, plunge: Path | None = None,
                   threads: int = 0, extra_sets=(), scene: Path | None = None) -> dict:
    """Runs the reference drop (`scene`, default the program's default scene, seed_rho500) with the given
    body density, `plunge run` stepping onto every 1 ms; returns its timeseries.csv as columns."""
    out = Path(out)
    command = [str(plunge_cli(plunge)), "run"] + ([str(scene)] if scene else [])
    command += ["--out", str(out), "--no-plots", "--no-snapshots", "--no-animation",
                "--set", f"body.density={density!r}", "--set", f"numerics.dx={dx!r}",
                "--set", f"run.t_end={t_end!r}", "--set", "run.output_interval=0.001",
                "--set", "run.picture_times=[]", "--set", f"numerics.threads={threads}",
                # Sub-steps landing on every 1 ms, as the FMU's do at a 1 ms communication step: the
                # difference to a coupled run is then the coupling's alone.
                "--set", "run.step_to_outputs=true"]
    for extra in extra_sets:
        command += ["--set", extra]
    subprocess.run(command, check=True, capture_output=True, text=True)
    return read_csv(out / "timeseries.csv")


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
