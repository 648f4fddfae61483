#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# dock_onboard as a program: clear errors and exit codes, then a live run against fake_autopilot
# over UDP (no setpoint, no OFFBOARD request while preflight fails), then dock_replay reproducing the
# run's per-tick outputs bit for bit from its raw log.
set -u
ONBOARD=$1 REPLAY=$2 FAKE=$3 WORK=$4
rm -rf "$WORK" && mkdir -p "$WORK"
fails=0
check() {  # check <name> <expected exit> <expected text> <command...>
  local name=$1 want=$2 text=$3; shift 3
  out=$("$@" 2>&1); rc=$?
  if [[ $rc -ne $want ]] || ! grep -q -- "$text" <<<"$out"; then
    echo "FAIL $name: exit $rc (want $want), output:"; echo "$out"; fails=$((fails + 1))
  else
    echo "ok   $name: exit $rc, '$text'"
  fi
}
base_cfg() {  # base_cfg <autopilot spec> <extra yaml>
  cat <<EOC
vehicle: {autopilot: px4, sysid: 1, compid: 1}
origin: {lat_deg: 40.82, lon_deg: -96.70, height_m: 350}
devices: {autopilot: "$1", command: "udp:127.0.0.1:24701"}
loop: {rate_hz: 50, autopilot_wait_s: 1.0, heartbeat_timeout_s: 1.0}
log: {dir: logs}
$2
EOC
}
base_cfg "udp:127.0.0.1:24540" "" > "$WORK/good.yaml"
printf 'vehicle: {autopilot: px4, sysid: 300}\n' > "$WORK/bad_range.yaml"
base_cfg "udp:127.0.0.1:24540" "limits: {tilt_max: 30}" > "$WORK/typo.yaml"
base_cfg "serial:/dev/airdock-no-such-tty:921600" "" > "$WORK/no_device.yaml"
base_cfg "udp:127.0.0.1:24540" "camera: {enabled: true, calibration: missing.yaml}" > "$WORK/no_calib.yaml"
base_cfg "udp:127.0.0.1:24701" "" > "$WORK/clash.yaml"   # the autopilot on the command port

check usage 2 "usage" "$ONBOARD"
check help 0 "usage: dock_onboard <config.yaml>" "$ONBOARD" --help
check help-not-a-file 0 "usage: dock_onboard" "$ONBOARD" "$WORK/good.yaml" --help
check version 0 "^dock_onboard [0-9]" "$ONBOARD" --version
check bad-option 2 "unexpected argument '--bogus'" "$ONBOARD" "$WORK/good.yaml" --bogus
check bad-duration 2 "is not a positive number" "$ONBOARD" "$WORK/good.yaml" --duration-s x
check replay-help 0 "usage: dock_replay" "$REPLAY" --help
check replay-usage 2 "no log given" "$REPLAY"
check missing-file 2 "cannot read the file" "$ONBOARD" "$WORK/none.yaml"
check out-of-range 2 "vehicle.sysid: 300 is outside" "$ONBOARD" "$WORK/bad_range.yaml"
check unknown-key 2 "limits.tilt_max: unknown key" "$ONBOARD" "$WORK/typo.yaml"
check no-calibration 2 "camera.calibration" "$ONBOARD" "$WORK/no_calib.yaml"
check check-config 0 "config ok" "$ONBOARD" "$WORK/good.yaml" --check-config
check device-clash 2 "devices.command and devices.autopilot are both on udp 127.0.0.1:24701" "$ONBOARD" "$WORK/clash.yaml" --check-config
check missing-device 3 "No such file or directory" "$ONBOARD" "$WORK/no_device.yaml"
rm -rf "$WORK/logs"
check no-autopilot 4 "no heartbeat from the autopilot" "$ONBOARD" "$WORK/good.yaml"
# A second run never overwrites the first one's log (names: start time UTC + pid).
check no-autopilot-again 4 "no heartbeat from the autopilot" "$ONBOARD" "$WORK/good.yaml"
n=$(ls "$WORK"/logs/onboard-*.adlog | wc -l)
if [[ $n -ne 2 ]]; then echo "FAIL logs: two runs left $n logs"; ls -l "$WORK/logs"; fails=$((fails + 1)); else echo "ok   logs: two runs, two logs"; fi

# Live run: the fake vehicle streams for 4 s; the operator says "start" after 0.5 s; preflight
# cannot pass (no GNSS, no gate, no camera), so dock_onboard streams no setpoint and requests no
# OFFBOARD (issue 14); the fake vehicle stops at 4 s and dock_onboard reports the lost autopilot
# (exit 4) one heartbeat timeout later.
rm -rf "$WORK/logs"
"$FAKE" 24540 24580 4 > "$WORK/fake.txt" 2>&1 &
fake=$!
# "start" once dock_onboard has opened its devices (its report says so; a busy machine may take
# longer than 0.5 s to load the program), then 0.5 s later.
rm -f "$WORK/onboard.txt"
( for _ in $(seq 100); do grep -q "realtime" "$WORK/onboard.txt" 2>/dev/null && break; sleep 0.05; done
  sleep 0.5; echo start > /dev/udp/127.0.0.1/24701 ) &
"$ONBOARD" "$WORK/good.yaml" --duration-s 8 > "$WORK/onboard.txt" 2>&1
rc=$?
wait $fake; frc=$?
cat "$WORK/fake.txt"
tail -4 "$WORK/onboard.txt"
if [[ $frc -ne 1 ]] || ! grep -q "^fake_autopilot: 0 setpoints, 0 mode requests, offboard never entered" "$WORK/fake.txt"; then
  echo "FAIL live: setpoints or a mode request reached the fake vehicle before preflight passed"; fails=$((fails + 1))
fi
if [[ $rc -ne 4 ]] || ! grep -q "lost the autopilot" "$WORK/onboard.txt"; then
  echo "FAIL live: dock_onboard exit $rc, want 4 with 'lost the autopilot'"; fails=$((fails + 1))
fi
if ! grep -q "operator: start (waiting for preflight)" "$WORK/onboard.txt"; then echo "FAIL live: start command not seen"; fails=$((fails + 1)); fi
log=$(ls "$WORK"/logs/*.adlog | head -1)
check replay-bit-for-bit 0 "outputs identical" "$REPLAY" "$log" --expect "${log%.adlog}.csv" --out "$WORK/replay.csv"
if grep -q ",engaged," "${log%.adlog}.csv"; then echo "FAIL live: engaged in the csv without preflight"; fails=$((fails + 1)); fi
# A corrupted log is refused with a clear error.
printf 'garbage' > "$WORK/bad.adlog"
check replay-bad-log 5 "not an airdock log" "$REPLAY" "$WORK/bad.adlog"
echo "$fails failures"
exit $((fails > 0))
