#!/usr/bin/env bash
# Makes every run that docs/validation.md reports, at full resolution: the cases' outputs under
# out/validation/<case>/ (each with the command that made it in command.txt), the drops' symmetry ensemble
# (scripts/drop_symmetry_ensemble.sh, out/drop_ensemble/) and the convergence study (scripts/convergence.py,
# out/convergence/ and its results.json). scripts/validation-report.py then writes docs/validation.md from them.
# Usage: scripts/validation-runs.sh [PREFIX...]   (no argument: everything; a prefix selects the cases whose
# names start with it, e.g. greenhow_lin_dx5; `drop_ensemble` and `convergence` select those two studies).
# THREADS=n sets the thread count (default 1); PLUNGE=path runs another binary (a frozen copy, so that a
# rebuild during the runs does not mix builds); COMMANDS_ONLY=1 writes the selected cases' command.txt and
# runs nothing. Takes about an hour and a half on one thread.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
plunge="${PLUNGE:-./target/release/plunge}"
[ -x "$plunge" ] || [ -n "${COMMANDS_ONLY:-}" ] || cargo build --release -p plunge-cli
threads="${THREADS:-1}"
out=out/validation
prefixes=("$@")
python="$root/.venv/bin/python"
[ -x "$python" ] || python=python3
mkdir -p "$out"

selected() { # name
    [ ${#prefixes[@]} -eq 0 ] && return 0
    local p
    for p in "${prefixes[@]}"; do [[ "$1" == "$p"* ]] && return 0; done
    return 1
}

quoted() { # the arguments as one would type them
    local a
    for a in "$@"; do
        if [[ "$a" =~ [^A-Za-z0-9_./=,:+-] ]]; then printf " '%s'" "$a"; else printf " %s" "$a"; fi
    done
}

run() { # name scene overrides...
    local name=$1 scene=$2
    shift 2
    selected "$name" || return 0
    mkdir -p "$out/$name"
    echo "plunge run$(quoted "$scene" "$@")" > "$out/$name/command.txt"
    [ -z "${COMMANDS_ONLY:-}" ] || return 0
    echo "== $name"
    RAYON_NUM_THREADS=$threads "$plunge" run "$scene" --out "$out/$name" "$@" --no-snapshots || true
}

if [ -z "${COMMANDS_ONLY:-}" ] && selected provenance; then
    { echo "date=$(date -u +%F)"
      echo "commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
      echo "version=$("$plunge" --version)"
      echo "threads=$threads"; } > "$out/provenance.txt"
fi

run still_tank_dx10 scenes/still_tank.toml --set numerics.dx=0.01
run sloshing_dx10 scenes/sloshing.toml --set numerics.dx=0.01
run sloshing_gamma0_dx10 scenes/sloshing.toml --set numerics.dx=0.01 --set numerics.density_invariance=0 --set 'free_surface.repulsion_pairs="surface"'
run dam_break_dx5 scenes/dam_break.toml --set numerics.dx=0.005
run dam_break_dx2.5 scenes/dam_break.toml --set numerics.dx=0.0025
for dx in 10 5 2.5; do
    m=$(python3 -c "print($dx/1000)")
    run "greenhow_lin_dx$dx" scenes/greenhow_lin_rho500.toml --set numerics.dx=$m
    run "buoyancy_dx$dx" scenes/buoyancy.toml --set numerics.dx=$m --set run.t_end=0.5 --set run.output_interval=0.01
done
# The density-500 cylinder held with its centre at the water line (where it floats): half the disc's buoyancy.
run buoyancy_surface_dx10 scripts/robustness/float_rho500_at_rest_30s.toml --set 'body.motion="fixed"' --set run.t_end=2.0
for rho in 250 500 750; do
    run "seed_rho${rho}_dx10" scenes/seed_rho$rho.toml --set numerics.dx=0.01
    run "seed_rho${rho}_dx5" scenes/seed_rho$rho.toml --set numerics.dx=0.005
    run "settle_rho${rho}_dx10" scenes/seed_rho$rho.toml --set numerics.dx=0.01 --set run.t_end=3.0 --set run.output_interval=0.01 --set 'run.picture_times=[]' --set probes.energy_budget=true
done
# The density-500 drop against its own sub-step grid (the FMU's communication step), up to contact + 0.3 s.
for sync in 0.001 0.0005; do
    run "sync_rho500_dx10_sync$sync" scenes/seed_rho500.toml --set numerics.dx=0.01 --set run.t_end=0.65 --set run.output_interval=0.001 --set run.step_to_outputs=true --set numerics.sync_interval=$sync --set 'run.picture_times=[]'
done
if [ -z "${COMMANDS_ONLY:-}" ] && selected drop_ensemble; then
    echo "== drop_ensemble"
    THREADS=$threads PLUNGE="$plunge" scripts/drop_symmetry_ensemble.sh || true
fi
if [ -z "${COMMANDS_ONLY:-}" ] && selected convergence; then
    echo "== convergence"
    "$python" scripts/convergence.py --plunge "$plunge" --threads "$threads" || true
fi
