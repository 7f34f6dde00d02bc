#!/usr/bin/env bash
# The seed's refinement loop, run once on the KP-2 (docs/SURROGATE_TRAINER.md, "The refinement loop"):
#   round 1  trains the EHK AeroDB on the campaign's first N1 cases (the beta-0 anchors and the space-filling
#            start of the Latin hypercube) and advises the next CFD cases where its uncertainty is largest;
#   CFD      runs the advised cases, then the rest of the Latin hypercube, which no round trains on: the test set;
#   round 2  retrains on round 1's cases plus the advised ones;
#   compare  the held-out error of both rounds on the test set, per base coefficient, EHK and CFD alone.
# Every step skips what is done, so rerunning the command resumes (CFD cases take minutes each).
#   deploy/aerodb-refinement.sh [N1]      (default 12)
# Reports go to data/aerodb/refinement/round-{1,2}/ and data/aerodb/refinement/comparison.md; the two AeroDBs,
# which only the comparison needs, to runs/aerodb-refinement/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
build="${VDT_BUILD_DIR:-build}"
n1="${1:-12}"
spec=config/training/kp2-ehk.yaml
plan=data/aero/cfd/campaign_plan.json
out=data/aerodb/refinement
runs=runs/aerodb-refinement
domain="${VDT_DOMAIN_ID:-0}"
mkdir -p "$out" "$runs"
for f in "$build/bin/surrogate-trainer" "$build/bin/kp2-cfd" "$build/data/kp2_aerodb.json"; do
  [ -e "$f" ] || { echo "aerodb-refinement: $f is missing; build first (deploy/build.sh)" >&2; exit 66; }
done

# The sites (deg) of the plan's cases from index $1 to $2 (python slice), as --holdout arguments.
plan_sites() {
  python3 - "$plan" "$1" "$2" <<'EOF'
import json, sys
cases = json.load(open(sys.argv[1]))["cases"]
lo, hi = int(sys.argv[2]), (int(sys.argv[3]) if sys.argv[3] else None)
print(" ".join(f"--holdout {c['alpha_deg']}:{c['beta_deg']}" for c in cases[lo:hi]))
EOF
}
# The sites of every finished case that is not among the plan's first N1: what round 1 must not see.
sites_beyond_round1() {
  python3 - "$plan" "$n1" <<'EOF'
import glob, json, sys
first = {c["case_id"] for c in json.load(open(sys.argv[1]))["cases"][: int(sys.argv[2])]}
out = []
for f in sorted(glob.glob("data/aero/cfd/cases/*.json")):
    j = json.load(open(f))
    if j.get("status") == "failed" or j["case_id"] in first or not j["case_id"].startswith("kp2-medium-"):
        continue
    out.append(f"--holdout {j['alpha_deg']}:{j['beta_deg']}")
print(" ".join(out) if out else "--holdout none")
EOF
}
train() {  # round, holdout arguments...
  local round=$1; shift
  "$build/bin/surrogate-trainer" --spec "$spec" --base "$build/data/kp2_aerodb.json" --domain "$domain" \
    --job-id "kp2-ehk-refinement-round-$round" --output "$runs/round-$round.json" --report-dir "$out/round-$round" "$@"
}

# 1. The campaign's first N1 cases.
[ "$(python3 -c "import json; print(len(json.load(open('$plan'))['cases']))")" -gt "$n1" ] ||
  { echo "aerodb-refinement: the plan has no cases beyond the first $n1 to test on" >&2; exit 65; }
"$build/bin/kp2-cfd" campaign --limit "$n1" --timeout "${TIMEOUT:-2400}"
libs/cfd/tools/cfd-dataset.sh "$build"
# 2. Round 1 and its advice (the test cases, once they exist, are held out so the round sees only its N1 cases).
# shellcheck disable=SC2046
train 1 $(sites_beyond_round1)
# 3. The advised cases, then the rest of the plan (the test set).
libs/cfd/tools/run-advised.sh "$out/round-1/cfd_advice.json"
"$build/bin/kp2-cfd" campaign --timeout "${TIMEOUT:-2400}"
libs/cfd/tools/cfd-dataset.sh "$build"
# 4. Both rounds on the same test set: round 1 again (the same training cases, now with the test set to report
#    on; its advice must come out as before), round 2 with the advised cases added.
cp "$out/round-1/cfd_advice.json" "$runs/round-1-advice-first.json"
# shellcheck disable=SC2046
train 1 $(sites_beyond_round1)
# shellcheck disable=SC2046
train 2 $(plan_sites "$n1" "")
python3 deploy/aerodb-refinement-compare.py "$runs/round-1-advice-first.json" "$out/round-1" "$out/round-2" \
  > "$out/comparison.md"
cat "$out/comparison.md"
