#!/usr/bin/env bash
# The seed's mission comparison (docs/SURROGATE_TRAINER.md): trains the single-source AeroDBs (kriging on the
# CFD, the viscous lattice and the vortex lattice alone) into runs/aerodb/, then flies the take-off, climb,
# cruise, descent and landing mission in lockstep on each of them, on the handbook AeroDB and on the EHK AeroDB
# (data/aerodb/kp2-ehk.json), with the same autopilot and gains, and writes the figure and the table of where
# they diverge to runs/mission-comparison/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${VDT_BUILD_DIR:-$root/build}"
out="${1:-$root/runs/mission-comparison}"
if [ ! -x "$build/bin/kp2-mission-compare" ] || [ ! -x "$build/bin/surrogate-trainer" ]; then
  "$root/deploy/install-deps.sh"
  "$root/deploy/build.sh"
fi
cd "$root"
args=(--aerodb "ehk=$root/data/aerodb/kp2-ehk.json" --aerodb "handbook=$build/data/kp2_aerodb.json")
for src in cfd viscous-lattice vlm; do
  db="$root/runs/aerodb/kp2-$src-kriging.json"
  "$build/bin/surrogate-trainer" --spec "config/training/kp2-$src-kriging.yaml" --base "$build/data/kp2_aerodb.json" \
    --domain "${VDT_DOMAIN_ID:-0}" > /dev/null
  args+=(--aerodb "$src=$db")
done
"$build/bin/kp2-mission-compare" "${args[@]}" --reference ehk --gains config/control/kp2_gains.yaml --out "$out"
