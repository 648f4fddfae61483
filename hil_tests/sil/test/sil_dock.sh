#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# SIL of the real onboard program: dock_onboard, unchanged, against dock_sil (a bench scenario's
# world behind MAVLink/UDP, UBX/UDP, tag corners/UDP and the gate firmware on UDP CAN), in real
# time on loopback ports 24810-24817. Asserts what the onboard program must do with real peers:
# every preflight check passes (RTK fixed, leader fix, tag seen, gate self-test, gate config hash),
# offboard is engaged after the setpoint stream, the mission leaves preflight and observes, the
# bench-format log is written, and dock_replay reproduces the run's outputs bit for bit. Whether
# an approach is flown and whether it docks are reported (dock_sil's capture and closest
# approach), not asserted: both vary between real-time runs, see docs/results/sil.md.
# usage: sil_dock.sh <dock_sil> <dock_onboard> <dock_replay> <scenario.yaml> <workdir>
set -u
SIL=$1 ONBOARD=$2 REPLAY=$3 SCENARIO=$4 WORK=$5
rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK" || exit 1
fail() { echo "FAIL: $*"; echo "--- dock_sil"; cat sil.txt; echo "--- dock_onboard"; cat onboard.txt; exit 1; }

"$SIL" "$SCENARIO" --duration-s 0 --base-port 24810 --write-calibration cam.yaml \
  --write-vehicle vehicle.yaml > /dev/null 2>&1
[ -s cam.yaml ] && [ -s vehicle.yaml ] || { echo "FAIL: dock_sil wrote no calibration/vehicle"; exit 1; }
{
  cat vehicle.yaml
  cat <<EOC
origin: {lat_deg: 40.82, lon_deg: -96.70, height_m: 350}
camera: {enabled: true, source: "udp:127.0.0.1:24814", calibration: cam.yaml}
devices: {autopilot: "udp:127.0.0.1:24810", gnss: "udp:127.0.0.1:24812",
          leader_gnss: "udp:127.0.0.1:24813", gate: "udp:24816:24815",
          command: "udp:127.0.0.1:24817", gnss_latency_min_s: 0.05}
log: {dir: logs}
EOC
} > onboard.yaml

"$SIL" "$SCENARIO" --duration-s 22 --base-port 24810 > sil.txt 2>&1 &
SIL_PID=$!
sleep 0.3
( for _ in $(seq 100); do grep -q "realtime" onboard.txt 2>/dev/null && break; sleep 0.05; done
  sleep 2.5; echo start > /dev/udp/127.0.0.1/24817 ) &
"$ONBOARD" onboard.yaml --duration-s 20 > onboard.txt 2>&1
RC=$?
wait $SIL_PID
SIL_RC=$?
[ $RC -eq 0 ] || fail "dock_onboard exit $RC"
grep -q "preflight: rtk_fixed ok, leader_fix ok, tag_seen ok, gate_self_test ok, gate_config_hash ok" \
  onboard.txt || fail "not every preflight check passed"
grep -q "preflight passed -> arm_gate" onboard.txt || fail "the mission never left preflight"
CSV=$(ls logs/onboard-*.csv | head -1)
ADLOG=${CSV%.csv}.adlog
awk -F, 'NR>1 && $4=="engaged"{e=1} END{exit !e}' "$CSV" || fail "offboard never engaged"
awk -F, 'NR>1 && $2=="observe"{a=1} END{exit !a}' "$CSV" || fail "the mission never observed"
# Whether an approach is flown varies between real-time runs (docs/results/sil.md): reported.
if awk -F, 'NR>1 && $2=="approach" && $3=="track"{a=1} END{exit !a}' "$CSV"; then
  echo "SIL: approach flown (track mode)"
else
  echo "SIL: no approach within the run (observation did not end)"
fi
[ -s "${CSV%.csv}.bench/trials/flight.csv" ] && [ -s "${CSV%.csv}.bench/summary.csv" ] ||
  fail "no bench-format log"
"$REPLAY" "$ADLOG" --expect "$CSV" > replay.txt 2>&1 || { cat replay.txt; fail "replay differs"; }
cat replay.txt
grep -v "^  " onboard.txt | grep -E "preflight passed|camera:|final phase|^end:"
cat sil.txt
awk -F, 'NR>1 && ($2!=p){printf "%.2f %s\n", $1/1e6, $2; p=$2}' "$CSV" | awk 'NR==1{t0=$1} {printf "  t=%.2f s %s\n", $1-t0, $2}'
[ $SIL_RC -eq 0 ] && echo "SIL: DOCKED (the gate captured the bar)" || echo "SIL: not docked"
exit 0
