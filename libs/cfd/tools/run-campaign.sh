#!/bin/bash
# The KP-2 CFD campaign driver (docs/CFD.md). Resumable: every step skips what is already done, so rerunning the
# same command continues where a stopped session left off. Run from the repository root:
#   mkdir -p runs/cfd && nohup nice -n 10 libs/cfd/tools/run-campaign.sh >> ${VDT_CFD_RUNS:-runs/cfd}/campaign.log 2>&1 &
set -u
cd "$(dirname "$0")/../../.."
BIN=${KP2_CFD:-build/bin/kp2-cfd}
mkdir -p "${VDT_CFD_RUNS:-runs/cfd}"
LEVEL=${LEVEL:-medium}
# simpleFoam's wall-clock limit per case (kp2-cfd's default 2400 s assumes free cores; raise it on a busy machine).
TIMEOUT=${TIMEOUT:-2400}
echo "=== run-campaign.sh start $(date -u +%FT%TZ) pid $$ level $LEVEL"
"$BIN" mesh --level "$LEVEL" > /dev/null || { echo "mesh failed"; exit 1; }
# 1. the two beta-0 mesh-study points on the campaign mesh (the campaign's first two cases)
"$BIN" campaign --level "$LEVEL" --limit 2 --timeout "$TIMEOUT"
# 2. the same two points on the coarse mesh (mesh study)
for a in 0 10; do
  id=$(printf 'kp2-coarse-a+%.2f-b+0.00-v25.0' "$a")
  f=data/aero/cfd/mesh_study/$id.json
  [ -f "$f" ] || "$BIN" case --level coarse --alpha "$a" --beta 0 --out "$f"
done
"$BIN" study $(ls data/aero/cfd/mesh_study/kp2-*.json 2>/dev/null) data/aero/cfd/cases/kp2-$LEVEL-a+0.00-b+0.00-v25.0.json \
  data/aero/cfd/cases/kp2-$LEVEL-a+10.00-b+0.00-v25.0.json > /dev/null 2>&1
# 3. the rest of the campaign
"$BIN" campaign --level "$LEVEL" --timeout "$TIMEOUT"
# 4. the fine level at alpha 0 (mesh study, costly: last)
f=data/aero/cfd/mesh_study/kp2-fine-a+0.00-b+0.00-v25.0.json
[ -f "$f" ] || "$BIN" case --level fine --alpha 0 --beta 0 --out "$f"
"$BIN" study $(ls data/aero/cfd/mesh_study/kp2-*.json 2>/dev/null) data/aero/cfd/cases/kp2-$LEVEL-a+0.00-b+0.00-v25.0.json \
  data/aero/cfd/cases/kp2-$LEVEL-a+10.00-b+0.00-v25.0.json > /dev/null 2>&1
echo "=== run-campaign.sh done $(date -u +%FT%TZ)"
