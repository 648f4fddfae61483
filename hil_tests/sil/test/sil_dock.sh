#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# SIL of the real onboard program: dock_onboard, unchanged, in dock_bench serve (a bench
# scenario's simulated vehicle behind MAVLink/UDP, UBX/UDP, the camera's rendered frames/UDP and
# the gate firmware on UDP CAN), lock-step on loopback ports 24810-24819. Runs the scenario twice
# with the rendered camera and asserts: every preflight check passes, offboard engages, the mission
# approaches and DOCKS (the gate captured the bar and the mission says docked), dock_onboard's
# AprilTag detector found the tag in the streamed frames (no datagram lost or malformed), the two
# runs' per-tick outputs are identical (lock-step: the same seed gives the same flight), the
# bench-format log is written, and dock_replay reproduces each run's outputs bit for bit from its
# raw log. A third run with the geometric camera (tag corners over UDP), started by the ground
# station's MAV_CMD_MISSION_START over MAVLink instead of the command socket, must be acknowledged,
# dock and replay too; every run's mission phases reach the ground station as STATUSTEXT.
# The scenario docks at 13.5 s: the runs are 16 s (dock_onboard 15.5 s).
# quick (sanitizer builds, where rendering and detecting every frame is ~15x slower): one
# rendered run and the geometric one, no second rendered run to compare (determinism is the
# Release stage's check; memory errors are this one's).
# usage: sil_dock.sh <dock_bench> <dock_onboard> <dock_replay> <scenario.yaml> <workdir> [full|quick]
set -u
HERE=$(cd "$(dirname "$0")" && pwd)
BENCH=$1 ONBOARD=$2 REPLAY=$3 SCENARIO=$4 WORK=$5 MODE=${6:-full}
rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK" || exit 1

run() {  # run <dir> <rendered|geometric> [extra serve options]
  local D=$1 CAM=$2 EXTRA=${3:-}
  mkdir -p "$D" && cd "$D" || exit 1
  "$BENCH" serve "$SCENARIO" --base-port 24810 --camera "$CAM" --write-config onboard.yaml \
    --config-only || { echo "FAIL: dock_bench serve wrote no config"; exit 1; }
  # shellcheck disable=SC2086
  "$BENCH" serve "$SCENARIO" --base-port 24810 --camera "$CAM" --duration-s 16 $EXTRA > sil.txt 2>&1 &
  local SIL_PID=$!
  "$ONBOARD" onboard.yaml --duration-s 15.5 > onboard.txt 2>&1
  local RC=$?
  wait $SIL_PID
  local SIL_RC=$?
  fail() { echo "FAIL ($D): $*"; echo "--- serve"; cat sil.txt; echo "--- dock_onboard"; cat onboard.txt; exit 1; }
  [ $RC -eq 0 ] || fail "dock_onboard exit $RC"
  grep -q "lock-step with the simulator" onboard.txt || fail "not in lock-step"
  grep -q "preflight: rtk_fixed ok, leader_fix ok, tag_seen ok, gate_self_test ok, gate_config_hash ok" \
    onboard.txt || fail "not every preflight check passed"
  grep -q "preflight passed -> arm_gate" onboard.txt || fail "the mission never left preflight"
  CSV=$(ls logs/onboard-*.csv | head -1)
  ADLOG=${CSV%.csv}.adlog
  awk -F, 'NR>1 && $4=="engaged"{e=1} END{exit !e}' "$CSV" || fail "offboard never engaged"
  awk -F, 'NR>1 && $2=="approach"{a=1} END{exit !a}' "$CSV" || fail "no approach"
  [ $SIL_RC -eq 0 ] || fail "the gate did not capture the bar (serve exit $SIL_RC)"
  grep -q "final phase docked" onboard.txt || fail "the mission did not end docked"
  # The ground station (serve) sees the companion's mission phases as STATUSTEXT.
  grep -q "GCS STATUSTEXT sev 6: airdock: mission: docked" sil.txt ||
    fail "no STATUSTEXT 'mission: docked' reached the ground station"
  if [ -n "$EXTRA" ]; then  # started by the ground station's MAV_CMD_MISSION_START
    grep -q "GCS: command 300 acknowledged by 1/191, result 0" sil.txt ||
      fail "the companion did not accept the ground station's MISSION_START"
    grep -q "operator: start (waiting for preflight)" onboard.txt || fail "no start from MAVLink"
    grep -q "preflight passed: engaging offboard" onboard.txt || fail "no engagement after preflight"
  fi
  if [ "$CAM" = rendered ]; then
    # "camera frames: F through the detector, T with the tag, ...; stream D datagrams, X frames
    # dropped incomplete, B bad datagrams": frames reached the detector, it found the tag, and
    # every frame the simulator sent arrived whole.
    local SENT
    SENT=$(sed -n 's/.* \([0-9]*\) camera frames,.*/\1/p' sil.txt)
    awk -v sent="$SENT" '/^camera frames:/ {f=$3; t=$7; d=$(NF-8); x=$(NF-6); b=$(NF-2); seen=1}
      END {exit !(seen && f > 0 && f == sent && t > 0 && x == 0 && b == 0 && d == 6 * sent)}' \
      onboard.txt || fail "the detector in dock_onboard did not see every frame whole, or no tag"
  fi
  [ -s "${CSV%.csv}.bench/trials/flight.csv" ] && [ -s "${CSV%.csv}.bench/summary.csv" ] ||
    fail "no bench-format log"
  "$REPLAY" "$ADLOG" --expect "$CSV" > replay.txt 2>&1 || { cat replay.txt; fail "replay differs"; }
  echo "== $D"
  cat replay.txt
  grep -v "^  " onboard.txt | grep -E "preflight passed|camera:|camera frames:|final phase|^end:"
  cat sil.txt
  awk -F, 'NR>1 && ($2!=p){printf "  t=%.2f s %s\n", ($1-1e9)/1e6, $2; p=$2}' "$CSV"
  cd "$WORK" || exit 1
}
# The rendered frames need a socket buffer of two 640 x 480 frames (dock_onboard raises it, past
# net.core.rmem_max only as root). Where that cannot be had, the runs fall back to the corners,
# loudly: dock_onboard itself exits 3 there, as it must on a vehicle.
CAMERA=rendered
# shellcheck source=frame_stream_env.sh
. "$HERE/frame_stream_env.sh"
if ! frame_stream_possible; then
  echo "NOTE: not root and net.core.rmem_max < $FRAME_STREAM_BUFFER_BYTES: the frame stream cannot be tested here;"
  echo "NOTE: the rendered runs fly the geometric camera (sysctl -w net.core.rmem_max=4194304)"
  CAMERA=geometric
fi
run a $CAMERA
run c geometric --start-via-mavlink
if [ "$MODE" = quick ]; then
  echo "SIL: DOCKED (quick: one rendered and one geometric run)"
  exit 0
fi
run b $CAMERA
CA=$(ls a/logs/onboard-*.csv) CB=$(ls b/logs/onboard-*.csv)
cmp -s "$CA" "$CB" || { echo "FAIL: two lock-step runs differ"; diff "$CA" "$CB" | head -5; exit 1; }
echo "SIL: DOCKED; two runs identical ($(wc -l < "$CA") ticks, $(md5sum < "$CA" | cut -c1-12))"
exit 0
