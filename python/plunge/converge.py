"""`converge(...)`: a scene at several spacings and the discretisation error of what it reports, by
`plunge converge` (the command-line program; the procedure of Celik et al. 2008, J. Fluids Eng. 130,
078001: apparent order, Richardson extrapolation and the fine-grid convergence index from the three
finest spacings, a series that oscillates or diverges flagged with only its finest difference)."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path
from typing import Iterable

from .monolithic import plunge_cli


class ConvergeError(RuntimeError):
    """`plunge converge` refused the study or could not run it; the message is the program's."""


def converge(scene: str | os.PathLike | None = None, dx: Iterable[float] = (), *, sets: Iterable[str] = (),
             times: Iterable[float] = (), out: str | os.PathLike = "out/converge",
             runs: Iterable[str | os.PathLike] = (), allow_offset: bool = False,
             plunge: str | os.PathLike | None = None, quiet: bool = False) -> dict:
    """Runs `scene` (a TOML file; None: the default scene) at each spacing `dx` (m) one after the other,
    reusing the already-written run folders `runs`, and returns `out`/convergence.json as a dict:
    `runs` (dx, folder, wall time, steps, particles, t reached, error) and `quantities`, each with `name`,
    `unit`, `dx` and `values` (fine to coarse), `convergence` ("monotone", "oscillatory", "divergent" or
    None with fewer than three values), `order`, `extrapolated`, `gci_fine` (relative to the finest
    value), `difference_fine` (finest − second) and `caution` (why the estimate is not to be taken at face
    value: an apparent order outside 0.5–4, or a finest pair within 1e-5 of each other), None where not
    defined or nothing to say.

    `sets` are scene overrides ("run.t_end=0.5") for every run, `times` the times after first contact
    (s) at which the penetration is compared. Spacings that do not divide the basin are refused unless
    `allow_offset`. Raises ConvergeError with the program's message when it refuses or fails."""
    command = [str(plunge_cli(plunge)), "converge"] + ([str(scene)] if scene is not None else [])
    command += ["--out", str(out)]
    dx = list(dx)
    if dx:
        command += ["--dx", ",".join(repr(float(d)) for d in dx)]
    runs = [str(r) for r in runs]
    if runs:
        command += ["--runs", ",".join(runs)]
    times = list(times)
    if times:
        command += ["--times", ",".join(repr(float(t)) for t in times)]
    for s in sets:
        command += ["--set", s]
    if allow_offset:
        command.append("--allow-offset")
    done = subprocess.run(command, stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE if quiet else None, text=True)
    if done.returncode != 0:
        message = (done.stderr or "").strip() or f"plunge converge exited with {done.returncode}"
        raise ConvergeError(message)
    return json.loads((Path(out) / "convergence.json").read_text())
