#!/usr/bin/env bash
# The reference drops' left–right wall-load gap (issue 14's symmetry bar) over an ensemble of runs that
# differ only below the solver's tolerances: the default, the pressure tolerance 9e-6 instead of 1e-5, and
# the free body's response tolerance 1e-2 / 3e-2 / 1e-3 instead of 1e-1 (1e-3 also with 9e-6). Each run
# is a correct solution to within its tolerances; how far their gaps spread says how much of one run's gap
# is its own trajectory (round-off grown after contact, docs/validation.md "The drops' left–right gap is
# grown, not made").
# Usage: scripts/drop_symmetry_ensemble.sh [DENSITY...]   (default 250 500 750; dx 10 mm, to 1.6 s)
# PLUNGE=path runs another binary; THREADS=n (default 2); outputs in out/drop_ensemble/rhoR/<member>/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
plunge="${PLUNGE:-./target/release/plunge}"
[ -x "$plunge" ] || cargo build --release -p plunge-cli
densities=("$@")
[ ${#densities[@]} -gt 0 ] || densities=(250 500 750)
python="$root/.venv/bin/python"
[ -x "$python" ] || python=python3

member() { # density name overrides...
    local rho=$1 name=$2
    shift 2
    RAYON_NUM_THREADS="${THREADS:-2}" "$plunge" run "scenes/seed_rho$rho.toml" --out "out/drop_ensemble/rho$rho/$name" \
        --no-plots --no-snapshots --set numerics.dx=0.01 --set run.t_end=1.6 --set run.output_interval=0.01 \
        --set 'run.picture_times=[]' --set probes.energy_budget=true "$@" > /dev/null
}

for rho in "${densities[@]}"; do
    member "$rho" default
    member "$rho" ppe_9e-6 --set numerics.ppe_tolerance=9e-6
    member "$rho" response_1e-2 --set numerics.response_tolerance=1e-2
    member "$rho" response_3e-2 --set numerics.response_tolerance=3e-2
    member "$rho" response_1e-3 --set numerics.response_tolerance=1e-3
    member "$rho" response_1e-3_ppe_9e-6 --set numerics.response_tolerance=1e-3 --set numerics.ppe_tolerance=9e-6
    "$python" scripts/drop_checks.py out/drop_ensemble/rho"$rho"/*
done
