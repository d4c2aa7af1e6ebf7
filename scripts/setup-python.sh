#!/usr/bin/env bash
# Creates (or completes) the Python environment of the FMU tests: .venv at the repository root with
# fmpy, pytest, numpy, fmu-manipulation-toolbox (fmutool), libcosimpy, pythonfmu (a body FMU for the libcosim
# test), matplotlib and, for the package's
# sweeps, dask, distributed, pandas and pyarrow, pinned in scripts/requirements-python.txt. Idempotent: a
# second run changes nothing and takes a few seconds. The package `plunge` itself (python/) is not
# installed here: the examples and tests import it from the checkout (python/ on sys.path); its wheel is
# scripts/build-wheel.sh's.
#
# Needs: python3 (3.9 or newer) with the venv module (Debian: python3-venv), and network access to PyPI.
# The C example test also needs gcc.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$root/.venv"
python="${PYTHON:-python3}"
requirements="$root/scripts/requirements-python.txt"

if [ ! -x "$venv/bin/python" ]; then
    echo "creating $venv"
    "$python" -m venv "$venv"
fi

# pip skips what is already installed at the pinned version.
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r "$requirements"

"$venv/bin/python" - <<'PY'
import importlib
for name in ["fmpy", "pytest", "numpy", "fmu_manipulation_toolbox", "libcosimpy", "dask", "distributed",
             "pandas", "pyarrow", "pythonfmu"]:
    importlib.import_module(name)
import fmpy, os
headers = os.path.join(os.path.dirname(fmpy.__file__), "c-code", "fmi2Functions.h")
assert os.path.exists(headers), f"fmpy ships no {headers}"
print("python environment ready:", ", ".join(["fmpy " + fmpy.__version__]))
PY
test -x "$venv/bin/fmutool" || { echo "fmutool missing from $venv/bin" >&2; exit 1; }
