#!/usr/bin/env bash
# Dumps plunge's pressure systems (Greenhow & Lin, 5 ms after contact, dx 10 / 5 / 2.5 mm) and runs
# another crate's AMG on them; prints plunge's own table first. Usage: peers/amg_crates/run.sh [DIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
dir="${1:-$root/out/amg_crates}"
cd "$root"
PLUNGE_DUMP_SYSTEM="$dir" cargo run --release --example pressure_solvers
cd "$root/peers/amg_crates"
cargo run --release -- "$dir" 2>/dev/null | grep -v "^Iteration" | tee "$dir/table.md"
