#!/usr/bin/env bash
# Builds the Debian package of a build directory with CPack (cmake/VdtInstall.cmake) and checks it from the
# outside, without installing it: its control fields, its file list (programs, configs under /etc/vdt, data,
# DDS profiles, launch files, PKI script, systemd units), that no file points back into the source or build
# tree, and that programs run from the extracted tree with their installed configs (--check-config, which
# loads the configs' data files too). As root, it then installs it with dpkg, runs the installed programs with
# /etc/vdt's configs, verifies the installed systemd units and purges it again (never where aam-vdt is already
# installed). Needs cpack and dpkg-deb; otherwise writes only into a temporary folder.
#   deploy/check-deb.sh BUILD_DIR [--keep DIR]     (DIR: also copy the .deb there)
set -euo pipefail

build=${1:?usage: deploy/check-deb.sh BUILD_DIR [--keep DIR]}
keep=""
if [[ ${2:-} == --keep ]]; then keep=${3:?--keep needs a folder}; fi
build=$(cd "$build" && pwd)
source_dir=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/vdt-deb-check.XXXXXX")
trap 'rm -rf "$work"' EXIT

failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
ok() { echo "ok: $*"; }

start=$(date +%s)
if ! (cd "$build" && cpack -G DEB -B "$work/pkg" >"$work/cpack.log" 2>&1); then
  tail -40 "$work/cpack.log" >&2
  echo "FAIL: cpack -G DEB" >&2
  exit 1
fi
deb=$(ls "$work"/pkg/*.deb 2>/dev/null | head -1)
[[ -n $deb ]] || { echo "FAIL: cpack made no .deb (see $work/cpack.log)" >&2; exit 1; }
echo "package: $(basename "$deb"), $(du -h "$deb" | cut -f1), made in $(( $(date +%s) - start )) s"
[[ -n $keep ]] && mkdir -p "$keep" && cp "$deb" "$keep/"

# Control fields.
info=$(dpkg-deb -f "$deb" Package Version Architecture Depends)
grep -q '^Package: aam-vdt$' <<<"$info" && ok "Package: aam-vdt" || fail "Package field: $info"
grep -q '^Architecture: amd64$' <<<"$info" && ok "Architecture: amd64" || fail "Architecture field: $info"
depends=$(dpkg-deb -f "$deb" Depends)
for d in fastdds-tools openssl libfastrtps2.9 libyaml-cpp0.7; do
  grep -q "$d" <<<"$depends" && ok "Depends has $d" || fail "Depends lacks $d: $depends"
done

# File list: what an installation must hold (docs/DEPLOYMENT.md "Installing").
dpkg-deb -c "$deb" | awk '{print $6}' | sed 's|^\./|/|' >"$work/files"
echo "files: $(grep -vc '/$' "$work/files")"
must_have=(
  /usr/bin/vdt /usr/bin/vdt-launch /usr/bin/vehicle-sim /usr/bin/d2p-gateway /usr/bin/flight-dynamics
  /usr/bin/aerodb-service /usr/bin/recorder
  /etc/vdt/vehicle-sim.yaml /etc/vdt/d2p-gateway.yaml /etc/vdt/flight-dynamics.yaml /etc/vdt/aerodb-service.yaml
  /etc/vdt/recorder.yaml /etc/vdt/vehicles/kp2-physical.yaml
  /usr/share/vdt/dds_profiles.xml /usr/share/vdt/dds/site.xml /usr/share/vdt/data/kp2_aerodb.json
  /usr/share/vdt/hosts/lan/twin.yaml /usr/share/vdt/pki/make-pki.sh
  /usr/lib/systemd/system/vdt@.service /usr/lib/systemd/system/vdt-launch@.service /usr/lib/systemd/system/vdt.target
)
for f in "${must_have[@]}"; do
  grep -qx "$f" "$work/files" && ok "has $f" || fail "missing $f"
done
if grep -q '^/usr/local/' "$work/files"; then fail "files under /usr/local"; else ok "nothing under /usr/local"; fi

# Extracted, not installed: nothing may point into the tree it was built from.
root="$work/root"
dpkg-deb -x "$deb" "$root"
if grep -rIl -e "$source_dir" -e "$build" "$root/etc" "$root/usr/share/vdt" "$root/usr/lib/systemd" 2>/dev/null | head -5 | grep -q .; then
  fail "files name the source or build tree: $(grep -rIl -e "$source_dir" -e "$build" "$root/etc" "$root/usr/share/vdt" "$root/usr/lib/systemd" | head -5 | tr '\n' ' ')"
else
  ok "no file names the source or build tree"
fi
if grep -l '@VDT_' "$root"/usr/lib/systemd/system/* >/dev/null 2>&1; then
  fail "units with a marker left: $(grep -h '@VDT_' "$root"/usr/lib/systemd/system/* | head -3)"
else
  ok "every unit has its paths written in"
fi
grep -q 'ExecStart=/usr/bin/' "$root/usr/lib/systemd/system/vdt@.service" && ok "vdt@.service runs /usr/bin" \
  || fail "vdt@.service does not run /usr/bin: $(grep ExecStart "$root/usr/lib/systemd/system/vdt@.service")"

# The configs live in /etc/vdt and find their data relative to themselves; run the programs from the
# extracted tree with those configs. The extracted tree keeps /etc beside /usr, as an installation does.
"$root/usr/bin/vdt" --version >"$work/version" 2>&1 && ok "vdt --version: $(cat "$work/version")" || fail "vdt --version: $(cat "$work/version")"
for svc in vehicle-sim d2p-gateway flight-dynamics aerodb-service recorder; do
  cfg="$root/etc/vdt/$svc.yaml"
  if out=$("$root/usr/bin/$svc" --config "$cfg" --check-config 2>&1); then
    ok "$svc --check-config with the installed config"
  else
    fail "$svc --check-config $cfg: $out"
  fi
done
# Every AeroDB the installed aerodb-service config offers is in the package, found relative to the config.
while read -r ref; do
  [[ -f "$root/etc/vdt/$ref" ]] && ok "aerodb-service.yaml's $ref is in the package" \
    || fail "aerodb-service.yaml names $ref, not in the package"
done < <(sed -n 's/^ *- *path: *\([^ #]*\).*/\1/p' "$root/etc/vdt/aerodb-service.yaml")
# A short real run of vehicle-sim from the extracted tree (loopback, a free port).
if timeout 5 "$root/usr/bin/vehicle-sim" --config "$root/etc/vdt/vehicle-sim.yaml" --port 0 --log-format json \
     >"$work/sim.out" 2>"$work/sim.err"; then :; fi
grep -q '"vehicle_sim.ready"' "$work/sim.err" && ok "vehicle-sim ran from the extracted tree" \
  || fail "vehicle-sim from the extracted tree: $(tail -3 "$work/sim.err")"

# Installed with dpkg (root only, and only where no aam-vdt is installed already, so a real installation is
# never touched): dpkg accepts it with its dependencies, the programs run from /usr/bin with /etc/vdt's configs,
# systemd-analyze verifies the installed units against the installed programs, and a purge leaves nothing.
installed=0
purge() { if ((installed)); then dpkg --purge aam-vdt >"$work/purge.log" 2>&1 || true; installed=0; fi; }
trap 'purge; rm -rf "$work"' EXIT
if [[ $(id -u) -ne 0 ]]; then
  echo "skip: dpkg -i (needs root)"
elif dpkg-query -W -f='${Status}' aam-vdt 2>/dev/null | grep -q 'install ok installed'; then
  echo "skip: dpkg -i (aam-vdt is installed on this machine already; it is left alone)"
elif [[ -e /usr/bin/vdt || -e /etc/vdt || -e /usr/share/vdt ]]; then
  echo "skip: dpkg -i (an installation outside dpkg is in /usr or /etc/vdt; it is left alone)"
elif ! dpkg -i "$deb" >"$work/dpkg.log" 2>&1; then
  installed=1
  fail "dpkg -i: $(tail -5 "$work/dpkg.log")"
else
  installed=1
  ok "dpkg -i $(basename "$deb")"
  /usr/bin/vdt --version >/dev/null 2>&1 && ok "/usr/bin/vdt runs" || fail "/usr/bin/vdt --version"
  for svc in vehicle-sim d2p-gateway flight-dynamics aerodb-service recorder; do
    if out=$("/usr/bin/$svc" --config "/etc/vdt/$svc.yaml" --check-config 2>&1); then
      ok "installed $svc --check-config /etc/vdt/$svc.yaml"
    else
      fail "installed $svc --check-config: $out"
    fi
  done
  if command -v systemd-analyze >/dev/null; then
    # vdt@.service is a template: verify an instance of it, as systemctl would start one.
    units=(/usr/lib/systemd/system/vdt.target)
    cp /usr/lib/systemd/system/vdt@.service "$work/vdt@recorder.service"
    cp /usr/lib/systemd/system/vdt-launch@.service "$work/vdt-launch@twin.service"
    if out=$(systemd-analyze verify "${units[@]}" "$work/vdt@recorder.service" "$work/vdt-launch@twin.service" 2>&1); then
      ok "systemd-analyze verify: vdt.target, vdt@recorder.service, vdt-launch@twin.service"
    else
      fail "systemd-analyze verify: $out"
    fi
  else
    echo "skip: systemd-analyze (not installed)"
  fi
  purge
  if [[ -e /usr/bin/vdt || -e /etc/vdt || -e /usr/share/vdt || -e /usr/lib/systemd/system/vdt@.service ]]; then
    fail "dpkg --purge left files: $(ls -d /usr/bin/vdt /etc/vdt /usr/share/vdt /usr/lib/systemd/system/vdt@.service 2>/dev/null | tr '\n' ' ')"
  else
    ok "dpkg --purge aam-vdt leaves nothing of it"
  fi
fi

if ((failures > 0)); then
  echo "$failures check(s) failed" >&2
  exit 1
fi
echo "all checks passed"
