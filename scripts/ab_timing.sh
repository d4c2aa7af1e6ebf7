#!/usr/bin/env bash
# Times two builds of plunge back to back, alternated, on the cases of issue 30 (2 threads):
# the still tank at dx 5 mm to 0.2 s, the Greenhow & Lin entry at dx 5 mm, the reference run.
#
#   scripts/ab_timing.sh BASE_BINARY NEW_BINARY [ROUNDS] [OUT_DIR]
#
# Each scene file is the build's own if BASE_SCENES / NEW_SCENES name a checkout (an older build may
# refuse a newer scene's keys). Prints one line per run: tag, case, round, wall time (s), steps,
# PPE iterations per step, ns per particle-step.
set -euo pipefail
base=${1:?base binary}; new=${2:?new binary}; rounds=${3:-2}; out=${4:-out/ab_timing}
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mkdir -p "$out"
one() { # tag binary scenes case round scene args...
  local tag=$1 bin=$2 scenes=$3 case=$4 k=$5 scene=$6; shift 6
  "$bin" run "$scenes/$scene" "$@" --set numerics.threads=2 --out "$out/${tag}_${case}_$k" \
    --no-plots --no-snapshots --no-animation > "$out/${tag}_${case}_$k.log" 2>&1
  python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print(sys.argv[2], round(s['wall_time_s'], 2), s['steps'], round(s['ppe_iterations_mean'], 2), round(s['ns_per_particle_step']))" \
    "$out/${tag}_${case}_$k/summary.json" "$tag $case $k"
}
for k in $(seq "$rounds"); do
  for tag in base new; do
    if [ "$tag" = base ]; then bin=$base; scenes=${BASE_SCENES:-$root}/scenes; else bin=$new; scenes=${NEW_SCENES:-$root}/scenes; fi
    one $tag "$bin" "$scenes" still "$k" still_tank.toml --set numerics.dx=0.005 --set run.t_end=0.2
    one $tag "$bin" "$scenes" gl5 "$k" greenhow_lin_rho500.toml --set numerics.dx=0.005
    one $tag "$bin" "$scenes" ref "$k" seed_rho500.toml
  done
done
