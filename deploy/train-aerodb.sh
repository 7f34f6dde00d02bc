#!/usr/bin/env bash
# Trains the KP-2 AeroDB by EHK from the shipped datasets (docs/SURROGATE_TRAINER.md): builds what is missing,
# runs surrogate-trainer on config/training/kp2-ehk.yaml (base: this build's handbook AeroDB), and writes
# data/aerodb/kp2-ehk.json, its report and seed figure (data/aerodb/kp2-ehk-report/) and the advised CFD cases.
#   deploy/train-aerodb.sh [SPEC]      (default config/training/kp2-ehk.yaml)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
spec="${1:-config/training/kp2-ehk.yaml}"
# A spec given relative to the caller's folder keeps pointing at it; the default is relative to the repository.
if [ -f "$spec" ] && [ "${spec#/}" = "$spec" ] && [ "$PWD" != "$root" ]; then spec="$PWD/$spec"; fi
cd "$root"
# Paths relative to the repository, so that the report and the AeroDB's provenance name no machine's folders.
build="${VDT_BUILD_DIR:-build}"
[ -f "$spec" ] || { echo "train-aerodb: spec $spec does not exist" >&2; exit 66; }
if [ ! -x "$build/bin/surrogate-trainer" ] || [ ! -f "$build/data/kp2_aerodb.json" ]; then
  deploy/install-deps.sh
  deploy/build.sh
fi
"$build/bin/surrogate-trainer" --spec "$spec" --base "$build/data/kp2_aerodb.json" --domain "${VDT_DOMAIN_ID:-0}"
