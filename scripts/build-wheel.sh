#!/usr/bin/env bash
# Builds the Python package's manylinux wheel: dist/plunge-<version>-py3-none-manylinux_2_XX_x86_64.whl,
# carrying plunge.fmu. Runs the release build of the FMU and the CLI and `plunge fmu` itself, then pip's
# wheel build (setuptools, in an isolated build environment) of a copy of python/ with the FMU in it, so
# the source tree gets no build/ or .egg-info folders. That wheel is tagged linux_x86_64, which no package
# index takes: `auditwheel repair` retags it with the lowest manylinux policy the FMU's shared library
# meets (its glibc symbol versions). auditwheel cannot see into the FMU (a zip), so the wheel also carries
# the FMU's binaries/linux64/plunge.so, taken out of it byte for byte, as plunge/_binaries/libplunge.so;
# the repair runs with `--patcher none`, so it fails rather than graft a library or patch that file.
#
#   scripts/build-wheel.sh [--out DIR]        # default DIR: dist/ at the repository root
#
# Needs: cargo, and python3 (or $PYTHON) with pip, venv and access to PyPI (for setuptools, and for
# auditwheel in a throwaway venv).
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
mkdir -p "$work/source/plunge/_binaries"
"$python" - "$work/source/plunge/plunge.fmu" "$work/source/plunge/_binaries/libplunge.so" <<'PY'
import shutil, sys, zipfile
with zipfile.ZipFile(sys.argv[1]) as fmu, fmu.open("binaries/linux64/plunge.so") as library:
    with open(sys.argv[2], "wb") as out:
        shutil.copyfileobj(library, out)
PY
"$python" -m pip wheel --quiet --disable-pip-version-check --no-deps --wheel-dir "$work/build" "$work/source"
"$python" -m venv "$work/tools"
"$work/tools/bin/python" -m pip install --quiet --disable-pip-version-check "auditwheel==6.8.2"
# The policy: auto, the lowest glibc the library's symbol versions allow (stdout is left for the path).
"$work/tools/bin/auditwheel" repair --plat auto --patcher none --wheel-dir "$work/dist" \
    "$work"/build/plunge-*.whl >&2
wheel="$(ls "$work"/dist/plunge-*.whl)"
case "$(basename "$wheel")" in
    plunge-*-py3-none-manylinux_*_x86_64.whl) ;;
    *) echo "auditwheel gave no manylinux wheel: $wheel" >&2; exit 1 ;;
esac
"$work/tools/bin/auditwheel" show "$wheel" >&2
mkdir -p "$out"
cp "$wheel" "$out/"
echo "$out/$(basename "$wheel")"
