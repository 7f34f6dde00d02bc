#!/usr/bin/env bash
# The main job: installs what is missing, builds, starts the services of a launch file, shows them live on
# the bus (vdt list, then vdt health once a second), and stops them all cleanly.
#   deploy/run.sh [--launch FILE] [--duration SECONDS]   (default config/launch/default.launch, 15 s; 0 = until Ctrl-C)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${VDT_BUILD_DIR:-$root/build}"
launch="$root/config/launch/default.launch"
duration=15
while [ $# -gt 0 ]; do
  case "$1" in
    --launch) launch="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    -h|--help) sed -n '2,4p' "$0"; exit 0 ;;
    *) echo "run.sh: unknown argument '$1' (see --help)" >&2; exit 64 ;;
  esac
done
[ -f "$launch" ] || { echo "run.sh: launch file $launch does not exist" >&2; exit 66; }

"$root/deploy/install-deps.sh"
"$root/deploy/build.sh"

export VDT_DOMAIN_ID="${VDT_DOMAIN_ID:-0}"
logs="$root/runs/$(date +%Y%m%d-%H%M%S)"
mkdir -p "$logs"
pids=()
names=()
stop_all() {
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  local status=0
  for i in "${!pids[@]}"; do
    if wait "${pids[$i]}"; then echo "run: ${names[$i]} stopped cleanly"; else
      rc=$?; echo "run: ${names[$i]} exited with $rc (log: $logs/${names[$i]}.log)"; status=1; fi
  done
  return $status
}
trap 'stop_all; exit 130' INT TERM

cd "$root"
while read -r program args; do
  [[ -z "$program" || "$program" == \#* ]] && continue
  if [ ! -x "$build/bin/$program" ]; then echo "run: $program is not built, skipped"; continue; fi
  # shellcheck disable=SC2086
  "$build/bin/$program" $args >"$logs/$program.log" 2>&1 &
  pids+=($!)
  names+=("$program")
  echo "run: started $program (pid $!, log $logs/$program.log)"
done <"$launch"

sleep 2
echo; echo "== topics and participants on domain $VDT_DOMAIN_ID =="
"$build/bin/vdt" list --wait 2
echo; echo "== service health (Ctrl-C to stop) =="
end=$((SECONDS + duration))
while [ "$duration" -eq 0 ] || [ $SECONDS -lt $end ]; do
  "$build/bin/vdt" health --wait 1
  echo
done
trap - INT TERM
stop_all
