#!/bin/bash
# Runs the CFD cases a training advised (surrogate-trainer's cfd_advice.json, docs/SURROGATE_TRAINER.md), one
# after the other, on the campaign's mesh. Resumable like run-campaign.sh: a case whose result file exists is
# skipped, so rerunning the same command continues. Run from the repository root:
#   nohup libs/cfd/tools/run-advised.sh [ADVICE] >> runs/cfd/campaign.log 2>&1 &
# ADVICE defaults to data/aerodb/kp2-ehk-report/cfd_advice.json. TIMEOUT (s) is simpleFoam's wall-clock limit.
set -u
cd "$(dirname "$0")/../../.."
advice=${1:-data/aerodb/kp2-ehk-report/cfd_advice.json}
TIMEOUT=${TIMEOUT:-2400}
[ -f "$advice" ] || { echo "run-advised: $advice does not exist" >&2; exit 66; }
# One line per case: case id, then its command, as the trainer wrote them (checked before anything runs).
cases=$(python3 - "$advice" <<'EOF'
import json, sys
path = sys.argv[1]
try:
    doc = json.load(open(path))
except ValueError as e:
    sys.exit(f"run-advised: {path}: not JSON: {e}")
if doc.get("format") != "vdt-cfd-advice":
    sys.exit(f"run-advised: {path}: format is {doc.get('format')!r}, expected 'vdt-cfd-advice'")
for i, c in enumerate(doc.get("cases", [])):
    cmd = c.get("command", "")
    if not cmd.startswith("build/bin/kp2-cfd case ") or "\t" in cmd or ";" in cmd or "&" in cmd or "|" in cmd:
        sys.exit(f"run-advised: {path}: cases[{i}].command is not a kp2-cfd case command: {cmd!r}")
    print(c["case_id"] + "\t" + cmd)
EOF
) || exit 65
# The advice names the binary relative to the repository; KP2_CFD points elsewhere (another build folder).
bin=${KP2_CFD:-build/bin/kp2-cfd}
echo "=== run-advised.sh start $(date -u +%FT%TZ) pid $$ advice $advice"
while IFS=$'\t' read -r id cmd; do
  [ -n "$id" ] || continue
  if [ -f "data/aero/cfd/cases/$id.json" ]; then
    echo "[$(date -u +%FT%TZ)] advised: $id already done, skipped"
    continue
  fi
  echo "[$(date -u +%FT%TZ)] advised: $id"
  read -r -a argv <<< "${cmd#build/bin/kp2-cfd }"
  "$bin" "${argv[@]}" --timeout "$TIMEOUT"
done <<< "$cases"
echo "=== run-advised.sh done $(date -u +%FT%TZ)"
