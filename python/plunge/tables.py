"""Columns (name -> numpy array) to and from CSV, atomic file writes, and matplotlib without a display."""

from __future__ import annotations

import csv
import io
import os
import tempfile
from pathlib import Path

import numpy as np


def write_atomically(path: str | os.PathLike, data: bytes | str) -> None:
    """Writes `data` to a temporary file beside `path`, then renames it to `path`: a reader (or a rerun)
    sees the whole file or none, also when the writer is killed half-way."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    mode = "wb" if isinstance(data, bytes) else "w"
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, mode, **({} if mode == "wb" else {"newline": ""})) as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def csv_text(columns: dict, header_comment: str | None = None) -> str:
    """The columns as CSV text: '# ' comment lines, a header row, floats with 9 significant digits."""
    f = io.StringIO()
    if header_comment:
        for line in header_comment.splitlines():
            f.write(f"# {line}\n")
    names = list(columns)
    w = csv.writer(f, lineterminator="\r\n")
    w.writerow(names)
    for row in zip(*(columns[n] for n in names)):
        w.writerow([f"{x:.9g}" if isinstance(x, (float, np.floating)) else x for x in row])
    return f.getvalue()


def write_csv(path: str | os.PathLike, columns: dict, header_comment: str | None = None) -> None:
    """Writes the columns (equal lengths) to a CSV file, creating its folder."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        f.write(csv_text(columns, header_comment))


def read_csv(path: str | os.PathLike) -> dict:
    """A CSV file of numbers (comment lines '#' skipped) as name -> numpy array."""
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
