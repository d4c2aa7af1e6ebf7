#!/usr/bin/env bash
# The robustness campaign of issue 17 beyond what CI runs; its figures are in docs/robustness.md.
#
#   scripts/robustness.sh campaign   10 000 random FMI call sequences (PLUNGE_ROBUSTNESS_FULL=1;
#                                    PLUNGE_ROBUSTNESS_SEED picks another set)
#   scripts/robustness.sh valgrind   200 load/unload and 1 000 instance cycles under valgrind memcheck
#   scripts/robustness.sh long       the 60 s still tank and the 30 s floating cylinder, dropped and
#                                    placed at rest (plunge run),
#                                    then scripts/long_runs.py on their time series
#   scripts/robustness.sh            all three, one after the other
#
# Everything is written to out/robustness/. The machine is shared: builds use one job, runs are niced
# and run one at a time.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
export CARGO_BUILD_JOBS="${CARGO_BUILD_JOBS:-1}"
out=out/robustness
mkdir -p "$out"

step() { printf '\n== %s\n' "$*"; }

test_binary() {
    cargo test --release -p plunge-fmu --test "$1" --no-run 2>&1 | sed -n 's/.*Executable .*(\(.*\))/\1/p' | tail -1
}

campaign() {
    step "random FMI call sequences (full campaign)"
    cargo build --release -p plunge-fmu
    local bin
    bin="$(test_binary random_call_sequences)"
    /usr/bin/time -f "wall %e s, peak resident %M kB" env PLUNGE_ROBUSTNESS_FULL=1 nice -n 10 \
        "$bin" random_call_sequences_keep --nocapture 2>&1 |
        grep -v 'NULL instance\|without callback' | tee "$out/campaign.log" | grep -E 'random FMI|test result|wall'
}

valgrind_cycles() {
    step "instance and load cycles under valgrind memcheck"
    cargo build --release -p plunge-fmu
    local bin
    bin="$(test_binary instance_cycles)"
    nice -n 10 valgrind --tool=memcheck --leak-check=full --show-leak-kinds=definite \
        --errors-for-leak-kinds=definite --error-exitcode=9 "$bin" --nocapture --test-threads=1 \
        >"$out/valgrind.log" 2>&1
    grep -E 'cycles|definitely|indirectly|possibly|ERROR SUMMARY|test result' "$out/valgrind.log"
}

long_runs() {
    step "long runs (plunge run, one thread each, one at a time)"
    cargo build --release -p plunge-cli
    for scene in still_tank_60s float_rho500_30s float_rho500_at_rest_30s; do
        /usr/bin/time -f "$scene: wall %e s" nice -n 10 target/release/plunge run \
            "scripts/robustness/$scene.toml" --set numerics.threads=1 --out "$out/$scene" \
            --no-plots --no-snapshots >"$out/$scene.log" 2>&1 || true
        tail -2 "$out/$scene.log"
    done
    python3 scripts/long_runs.py "$out"
}

case "${1:-all}" in
campaign) campaign ;;
valgrind) valgrind_cycles ;;
long) long_runs ;;
all)
    campaign
    valgrind_cycles
    long_runs
    ;;
*)
    echo "usage: $0 [campaign|valgrind|long]" >&2
    exit 2
    ;;
esac
