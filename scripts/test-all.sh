#!/usr/bin/env bash
# The whole test suite, as CI runs it: formatting, lints, the Rust tests (unit, physics, CLI, FMU ABI),
# the FMU package, and the Python/C peer tests (fmpy, fmutool, libcosimpy, a C program against the
# official FMI headers). Installs the Python environment itself (.venv, see scripts/setup-python.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

step() { printf '\n== %s\n' "$*"; }

step "cargo fmt --check"
cargo fmt --all --check

step "function and file lengths"
python3 scripts/function_lengths.py

step "cargo clippy -D warnings"
cargo clippy --workspace --all-targets --release -- -D warnings

step "cargo build --release"
cargo build --workspace --release

step "cargo test --release"
cargo test --workspace --release

step "plunge fmu"
./target/release/plunge fmu
./target/release/plunge fmu --fmi-version 3

step "python environment"
scripts/setup-python.sh

step "pytest tests/python"
.venv/bin/python -m pytest tests/python -q
