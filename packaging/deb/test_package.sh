#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The .deb as the vehicle gets it (test package_deb, label package): built from the host tree by
# build_deb.sh, installed by dpkg into a scratch root (dpkg --root, its own status database,
# maintainer scripts run chrootless with DPKG_ROOT set), the unit checked by systemd-analyze
# verify, the unit's own ExecStartPre (--check-config on the packaged /etc/airdock/onboard.yaml)
# run, then the packaged dock_onboard flown in lock-step against dock_bench serve (geometric
# camera, ports 24840-24849) with its log in the root's /var/log/airdock, and the packaged
# dock_replay reproducing that log bit for bit; --record-detections writes the extrinsics log.
# Not shown here (no systemd as PID 1 in this sandbox, and no changes to the machine's users):
# systemd starting the unit, Restart=, LogsDirectory= creating /var/log/airdock, the postinst
# creating the airdock user (it is skipped under DPKG_ROOT); docs/package.md says how to check
# those on the vehicle.
# usage: test_package.sh <build dir> <dock_bench> <scenario.yaml> <work dir>
set -u
HERE=$(cd "$(dirname "$0")" && pwd)
BUILD=$1 BENCH=$2 SCENARIO=$3 WORK=$4
rm -rf "$WORK" && mkdir -p "$WORK" || exit 1
fails=0
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fails=$((fails + 1)); }

DEB=$("$HERE/build_deb.sh" amd64 "$BUILD" "$WORK/out" | tail -1)
[[ -f "$DEB" ]] || { echo "FAIL: build_deb.sh made no package"; exit 1; }
ok "built $(basename "$DEB") ($(du -k "$DEB" | cut -f1) kB)"
info=$(dpkg-deb --info "$DEB")
dep=$(sed -n 's/^ Depends: //p' <<<"$info")
grep -q "libyaml-cpp" <<<"$dep" && grep -q "libc6 (>=" <<<"$dep" && ok "Depends: $dep" ||
  bad "Depends lacks libc6 / libyaml-cpp: '$dep'"
files=$(dpkg-deb --contents "$DEB")
for f in ./usr/bin/dock_onboard ./usr/bin/dock_replay ./usr/bin/dock_calibrate ./usr/bin/dock_gate \
  ./lib/systemd/system/airdock.service ./etc/airdock/onboard.yaml ./usr/share/doc/airdock/config.md; do
  grep -q " $f\$" <<<"$files" || bad "package lacks $f"
done
[[ "$(dpkg-deb --ctrl-tarfile "$DEB" | tar -xO ./conffiles)" == "/etc/airdock/onboard.yaml" ]] &&
  ok "conffiles: /etc/airdock/onboard.yaml" || bad "conffiles is not /etc/airdock/onboard.yaml"

# Installed by dpkg into a scratch root with its own database.
R="$WORK/root"
mkdir -p "$R/var/lib/dpkg/info" "$R/var/lib/dpkg/updates" "$R/var/lib/dpkg/triggers"
touch "$R/var/lib/dpkg/status"
if dpkg --root="$R" --log=/dev/null --force-script-chrootless --force-depends -i "$DEB" \
  >"$WORK/dpkg.txt" 2>&1; then
  ok "dpkg --root -i"
else
  cat "$WORK/dpkg.txt"; bad "dpkg -i into the scratch root failed"
fi
st=$(dpkg --root="$R" -s airdock 2>&1)
grep -q "^Status: install ok installed" <<<"$st" && grep -q "/etc/airdock/onboard.yaml [0-9a-f]\{32\}" <<<"$st" &&
  ok "dpkg -s: installed, conffile registered" || { echo "$st"; bad "not installed with its conffile"; }
UNIT="$R/lib/systemd/system/airdock.service"
if command -v systemd-analyze >/dev/null; then
  # Against this machine's systemd units (the targets it names), with the installed unit's
  # program paths pointed into the scratch root (verify checks that they exist).
  mkdir -p "$WORK/unit"
  sed "s|/usr/bin/|$R/usr/bin/|g; s|/etc/airdock/|$R/etc/airdock/|g" "$UNIT" >"$WORK/unit/airdock.service"
  if out=$(systemd-analyze verify "$WORK/unit/airdock.service" 2>&1) && [[ -z "$out" ]]; then
    ok "systemd-analyze verify: no complaint"
  else
    echo "$out"; bad "systemd-analyze verify"
  fi
else
  echo "NOTE: systemd-analyze not installed: the unit file is not verified"
fi
for k in "Restart=on-failure" "RestartSec=" "LogsDirectory=airdock" "User=airdock" \
  "ExecStartPre=/usr/bin/dock_onboard /etc/airdock/onboard.yaml --check-config"; do
  grep -q "^$k" "$UNIT" || bad "the unit lacks $k"
done

# The unit's ExecStartPre, as systemd would run it, with the paths inside the scratch root.
pre=$(sed -n 's/^ExecStartPre=//p' "$UNIT" | sed "s|/usr/bin/|$R/usr/bin/|; s|/etc/airdock/|$R/etc/airdock/|")
out=$($pre 2>&1) && grep -q "config ok" <<<"$out" && ok "ExecStartPre: $(tail -1 <<<"$out")" ||
  { echo "$out"; bad "the packaged config does not pass its own check"; }
"$R/usr/bin/dock_onboard" --version | grep -q "^dock_onboard " && ok "$("$R/usr/bin/dock_onboard" --version)" ||
  bad "packaged dock_onboard --version"

# Flown: the packaged program in lock-step with the simulator, its log where the unit puts it.
mkdir -p "$WORK/sil" "$R/var/log/airdock" && cd "$WORK/sil" || exit 1
"$BENCH" serve "$SCENARIO" --base-port 24840 --camera geometric --write-config onboard.yaml \
  --config-only >/dev/null || { echo "FAIL: serve wrote no config"; exit 1; }
sed -i "s|^log: {dir: logs}\$|log: {dir: $R/var/log/airdock}|" onboard.yaml
grep -q "dir: $R/var/log/airdock" onboard.yaml || bad "cannot point the SIL config's log at the root"
"$BENCH" serve "$SCENARIO" --base-port 24840 --camera geometric --duration-s 16 >serve.txt 2>&1 &
serve=$!
"$R/usr/bin/dock_onboard" onboard.yaml --duration-s 15 --record-detections detections.csv \
  >onboard.txt 2>&1
rc=$?
wait $serve
src=$?
[[ $rc -eq 0 ]] && grep -q "lock-step with the simulator" onboard.txt && ok "flown in lock-step: $(grep '^final phase' onboard.txt)" ||
  { tail -20 onboard.txt; bad "packaged dock_onboard exit $rc in lock-step"; }
[[ $src -eq 0 ]] && ok "serve: the gate captured the bar" || { tail -5 serve.txt; bad "serve exit $src"; }
# The extrinsics recording mode: one 15-field line per tag pose, as many as it says it wrote.
n=$(grep -vc '^#' detections.csv 2>/dev/null)
said=$(sed -n 's/^detections: \([0-9]*\) written.*/\1/p' onboard.txt)
fields=$(grep -v '^#' detections.csv 2>/dev/null | awk -F, '{print NF}' | sort -u)
[[ "${n:-0}" -gt 0 && "$n" == "$said" && "$fields" == 15 ]] &&
  ok "--record-detections: $n detection lines for dock_calibrate extrinsics" ||
  bad "--record-detections: $n lines, $said said, fields '$fields'"
log=$(ls "$R"/var/log/airdock/onboard-*.adlog 2>/dev/null | head -1)
if [[ -n "$log" ]]; then
  ok "log written: ${log#"$R"} ($(du -k "$log" | cut -f1) kB)"
  "$R/usr/bin/dock_replay" "$log" --expect "${log%.adlog}.csv" >replay.txt 2>&1 &&
    ok "packaged dock_replay: $(tail -1 replay.txt)" || { cat replay.txt; bad "replay of the packaged run"; }
else
  bad "no log in $R/var/log/airdock"
fi
echo "$fails failures"
exit $((fails > 0))
