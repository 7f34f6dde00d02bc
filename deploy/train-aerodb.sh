#!/usr/bin/env bash
# Trains the KP-2 AeroDB by EHK from the shipped datasets (docs/SURROGATE_TRAINER.md): builds what is missing,
# runs surrogate-trainer on config/training/kp2-ehk.yaml (base: this build's handbook AeroDB), and writes
# data/aerodb/kp2-ehk.json, its report and seed figure (data/aerodb/kp2-ehk-report/) and the advised CFD cases.
#   deploy/train-aerodb.sh [SPEC]      (default config/training/kp2-ehk.yaml)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${VDT_BUILD_DIR:-$root/build}"
spec="${1:-$root/config/training/kp2-ehk.yaml}"
[ -f "$spec" ] || { echo "train-aerodb: spec $spec does not exist" >&2; exit 66; }
if [ ! -x "$build/bin/surrogate-trainer" ] || [ ! -f "$build/data/kp2_aerodb.json" ]; then
  "$root/deploy/install-deps.sh"
  "$root/deploy/build.sh"
fi
cd "$root"
"$build/bin/surrogate-trainer" --spec "$spec" --base "$build/data/kp2_aerodb.json" --domain "${VDT_DOMAIN_ID:-0}"
