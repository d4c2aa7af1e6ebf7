#!/usr/bin/env bash
# Runs the validation cases of docs/validation.md at full resolution and writes their outputs under
# out/validation/<case>/; scripts/validation-report.py then turns them into docs/validation.md.
# Usage: scripts/validation-runs.sh [PREFIX...]   (no argument: every case; a prefix selects the cases
# whose names start with it, e.g. greenhow_lin_dx5). THREADS=n sets the thread count (default 1); PLUNGE=path
# runs another binary (a frozen copy, so that a rebuild during the runs does not mix builds).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
plunge="${PLUNGE:-./target/release/plunge}"
[ -x "$plunge" ] || cargo build --release -p plunge-cli
threads="${THREADS:-1}"
out=out/validation
prefixes=("$@")

run() { # name scene overrides...
    local name=$1 scene=$2 selected=0
    shift 2
    if [ ${#prefixes[@]} -eq 0 ]; then selected=1; fi
    for p in "${prefixes[@]}"; do [[ "$name" == "$p"* ]] && selected=1; done
    [ $selected -eq 1 ] || return 0
    echo "== $name"
    RAYON_NUM_THREADS=$threads "$plunge" run "$scene" --out "$out/$name" "$@" --no-snapshots || true
}

run still_tank_dx10 scenes/still_tank.toml --set numerics.dx=0.01
run sloshing_dx10 scenes/sloshing.toml --set numerics.dx=0.01
run sloshing_seed_dx10 scenes/sloshing.toml --set numerics.dx=0.01 --set numerics.density_invariance=0 --set 'free_surface.repulsion_pairs="surface"' 
run dam_break_dx5 scenes/dam_break.toml --set numerics.dx=0.005
run dam_break_dx2.5 scenes/dam_break.toml --set numerics.dx=0.0025
for dx in 10 5 2.5; do
    m=$(python3 -c "print($dx/1000)")
    run "greenhow_lin_dx$dx" scenes/greenhow_lin_rho500.toml --set numerics.dx=$m
    run "buoyancy_dx$dx" scenes/buoyancy.toml --set numerics.dx=$m --set run.t_end=0.5 --set run.output_interval=0.01
done
for rho in 250 500 750; do
    run "seed_rho${rho}_dx10" scenes/seed_rho$rho.toml --set numerics.dx=0.01
    run "seed_rho${rho}_dx5" scenes/seed_rho$rho.toml --set numerics.dx=0.005
    run "settle_rho${rho}_dx10" scenes/seed_rho$rho.toml --set numerics.dx=0.01 --set run.t_end=3.0 --set run.output_interval=0.01 "--set" "run.picture_times=[]"
    run "settle_seed_rho${rho}_dx10" scenes/seed_rho$rho.toml --set numerics.dx=0.01 --set run.t_end=3.0 --set run.output_interval=0.01 "--set" "run.picture_times=[]" --set numerics.density_invariance=0 --set 'free_surface.repulsion_pairs="surface"' --set numerics.body_separation=false --set numerics.dry_body_atmosphere=false
done
