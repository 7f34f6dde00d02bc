#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the tele-operation scenario end to end (vdt-scenario:
# every part as its own process, engage, the operator's square, land, clean stop, report), then prints where the
# report is. With --launch it instead starts the services of a launch file and shows them live on the bus.
#   deploy/run.sh [--scenario FILE]                      (default config/scenarios/square.yaml)
#   deploy/run.sh --launch FILE [--duration SECONDS]     (e.g. config/launch/default.launch, 15 s; 0 = until Ctrl-C)
#   deploy/run.sh --console [--duration SECONDS]         (the system with vr-renderer and the operator console, until
#                                                         Ctrl-C; fly it from the printed URL, docs/VR_CONSOLE.md)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${VDT_BUILD_DIR:-$root/build}"
launch=""
scenario="$root/config/scenarios/square.yaml"
duration=15
console=0
duration_set=0
while [ $# -gt 0 ]; do
  case "$1" in
    --launch) launch="$2"; shift 2 ;;
    --scenario) scenario="$2"; shift 2 ;;
    --duration) duration="$2"; duration_set=1; shift 2 ;;
    --console) launch="$root/config/launch/console.launch"; console=1; shift ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "run.sh: unknown argument '$1' (see --help)" >&2; exit 64 ;;
  esac
done
if [ -n "$launch" ]; then
  [ -f "$launch" ] || { echo "run.sh: launch file $launch does not exist" >&2; exit 66; }
else
  [ -f "$scenario" ] || { echo "run.sh: scenario file $scenario does not exist" >&2; exit 66; }
fi

"$root/deploy/install-deps.sh"
"$root/deploy/build.sh"

export VDT_DOMAIN_ID="${VDT_DOMAIN_ID:-0}"
# The bus asks for 4 MiB UDP socket buffers (config/dds/profiles.xml); the kernel gives no more than these.
for key in rmem_max wmem_max; do
  have="$(cat /proc/sys/net/core/$key 2>/dev/null || echo 0)"
  if [ "$have" -lt 4194304 ]; then
    echo "run: net.core.$key is $have; many vehicles on one bus need 4194304 (sysctl -w net.core.$key=4194304)" >&2
  fi
done
if [ -z "$launch" ]; then
  # The scenario starts, watches and stops every part itself; its exit status is the job's.
  cd "$root"
  run_dir="$root/runs/scenario-$(date +%Y%m%d-%H%M%S)"
  status=0
  "$build/bin/vdt-scenario" --config "$scenario" --output-dir "$run_dir" || status=$?
  echo
  echo "run: scenario report: $run_dir/scenario_summary.md (JSON: scenario_summary.json, plots: $run_dir/report/)"
  [ -f "$run_dir/scenario_summary.md" ] && cat "$run_dir/scenario_summary.md"
  exit $status
fi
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
if [ "$console" -eq 1 ]; then
  [ "$duration_set" -eq 1 ] || duration=0  # the console runs until Ctrl-C unless told otherwise
  echo; echo "run: operator console: http://127.0.0.1:8080/  (renderer: http://127.0.0.1:8090/stream.mjpg)"
fi
echo; echo "== topics and participants on domain $VDT_DOMAIN_ID =="
"$build/bin/vdt" list --wait 2
echo; echo "== service health (Ctrl-C to stop) =="
# One observer for the whole run, its table printed every second: a new participant per refresh would give
# discovery a second each time, and running services would vanish from a refresh and come back.
if [ "$duration" -eq 0 ]; then
  "$build/bin/vdt" health --wait 2 --watch || true
else
  timeout --signal=INT "$duration" "$build/bin/vdt" health --wait 2 --watch || true
fi
trap - INT TERM
stop_all
