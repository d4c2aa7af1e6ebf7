#!/usr/bin/env bash
# Builds the Python package's platform wheel: dist/plunge-<version>-py3-none-<platform>.whl, carrying
# plunge.fmu. Runs the release build of the FMU and the CLI and `plunge fmu` itself, then pip's wheel
# build (setuptools, in an isolated build environment) of a copy of python/ with the FMU in it, so the
# source tree gets no build/ or .egg-info folders.
#
#   scripts/build-wheel.sh [--out DIR]        # default DIR: dist/ at the repository root
#
# Needs: cargo, and python3 (or $PYTHON) with pip and access to PyPI (for setuptools).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$root/dist"
if [ "${1:-}" = "--out" ] && [ -n "${2:-}" ]; then
    out="$(mkdir -p "$2" && cd "$2" && pwd)"
elif [ $# -gt 0 ]; then
    echo "usage: scripts/build-wheel.sh [--out DIR]" >&2
    exit 2
fi
python="${PYTHON:-python3}"

cd "$root"
cargo build --release -p plunge-fmu -p plunge-cli
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp -r "$root/python" "$work/source"
find "$work/source" -name __pycache__ -prune -exec rm -rf {} +
"$root/target/release/plunge" fmu --out "$work/source/plunge/plunge.fmu"
"$python" -m pip wheel --quiet --disable-pip-version-check --no-deps --wheel-dir "$work/dist" "$work/source"
wheel="$(ls "$work"/dist/plunge-*.whl)"
mkdir -p "$out"
cp "$wheel" "$out/"
echo "$out/$(basename "$wheel")"
