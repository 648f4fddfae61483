#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# SIL failsafe tests (docs/sil.md §Failsafe tests): dock_onboard, unchanged, in dock_bench serve
# lock-step (geometric camera) on the autopilot-side rows of docs/failsafe.md. Each case is judged
# on what was sent and what happened - the autopilot's mode requests and modes as serve prints
# them, the setpoints in dock_onboard's per-tick CSV, the mission's final phase - in simulated
# time, never on wall-clock time.
#   link_loss        MAVLink lost 0.7 s while observing: the autopilot's offboard loss -> Hold;
#                    dock_onboard hands over; when the link returns: no setpoint, no OFFBOARD.
#   takeover         the pilot's mode switch while observing: no setpoint and no mode request
#                    after it; the autopilot stays in position mode.
#   imu_stop         the IMU / attitude stream stops 2 s: dock_onboard asks for the autopilot's
#                    Hold and stops streaming; nothing re-engages when the IMU returns.
#   preflight_fails  the camera dark from the start: the start is refused, no setpoint and no
#                    mode request ever reach the autopilot.
#   restart          dock_onboard killed (SIGKILL) mid-approach and started again: the autopilot
#                    holds (COM_OF_LOSS_T); the restarted process streams nothing and requests
#                    nothing by itself.
# usage: sil_failsafe.sh <dock_bench> <dock_onboard> <scenario_dir> <workdir> <case> [base_port]
set -u
BENCH=$1 ONBOARD=$2 SCEN=$3 WORK=$4 CASE=$5 PORT=${6:-24860}
SCENARIO=$SCEN/sil-$CASE.yaml
rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK" || exit 1
fail() {
  echo "FAIL ($CASE): $*"
  echo "--- serve"; cat sil.txt
  for f in onboard*.txt; do echo "--- $f"; grep -v "^  " "$f"; done
  exit 1
}
"$BENCH" serve "$SCENARIO" --base-port "$PORT" --camera geometric --write-config onboard.yaml \
  --config-only || { echo "FAIL: dock_bench serve wrote no config"; exit 1; }

# The time (simulated s) of serve's first line matching a pattern, or empty.
t_of() { sed -n "s|^dock_bench serve: \[\([0-9.]*\)\] $1.*|\1|p" sil.txt | head -1; }
# Setpoints dock_onboard sent (per-tick CSV column sent) after simulated time $2 in CSV $1, or
# in the phase $3 when given.
sent_after() {
  awk -F, -v t0="$2" -v ph="${3:-}" 'NR==1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    ($1 - 1e9) / 1e6 > t0 && $c["sent"] == 1 && (ph == "" || $c["phase"] == ph) { n++ }
    END { print n + 0 }' "$1"
}
# DO_SET_MODE <mode> requests serve received after simulated time $2.
requests_after() {
  awk -v m="$1" -v t0="$2" '$0 ~ "\\] DO_SET_MODE " m " from" {
    t = $3; gsub(/[\[\]]/, "", t); if (t + 0 > t0) n++ } END { print n + 0 }' sil.txt
}
end_mode() { sed -n 's/^dock_bench serve: end at [0-9.]* s: [0-9]* setpoints, mode \([a-z]*\),.*/\1/p' sil.txt; }

if [ "$CASE" = restart ]; then
  "$BENCH" serve "$SCENARIO" --base-port "$PORT" --camera geometric --duration-s 20 \
    --companion-restarts 1 --restart-gap-s 2 > sil.txt 2>&1 &
  SIL_PID=$!
  "$ONBOARD" onboard.yaml > onboard1.txt 2>&1 &
  OB=$!
  # Killed once its mission is in the approach (its own report; the kill's simulated time is
  # whatever it is: the verdict below does not depend on it).
  for _ in $(seq 600); do grep -q "mission: approach" onboard1.txt && break; sleep 0.05; done
  grep -q "mission: approach" onboard1.txt || { kill $OB; fail "the first run never reached the approach"; }
  kill -9 $OB; wait $OB 2>/dev/null
  # systemd's Restart=on-failure: a new process, the same config; serve lets the world fly on
  # without a companion for 2 s (simulated) once it noticed the silence, then waits for it.
  for _ in $(seq 600); do grep -q "waiting for the restarted companion" sil.txt && break; sleep 0.05; done
  "$ONBOARD" onboard.yaml --duration-s 5 > onboard2.txt 2>&1
  RC2=$?
  wait $SIL_PID
  [ $RC2 -eq 0 ] || fail "the restarted dock_onboard exit $RC2"
  CSV2=$(ls -t logs/onboard-*.csv | head -1)
  grep -q "companion 2 connected" sil.txt || fail "the restarted companion never connected"
  grep -q "^dock_bench serve: \[[0-9.]*\] companion 1: [0-9]* setpoints, 1 OFFBOARD requests (1 accepted)" sil.txt ||
    fail "the first companion did not engage once"
  grep -q "^dock_bench serve: \[[0-9.]*\] companion 2: 0 setpoints, 0 OFFBOARD requests (0 accepted), 0 hold requests" sil.txt ||
    fail "the restarted companion streamed or requested a mode by itself"
  [ "$(t_of "autopilot: hold (offboard loss")" != "" ] || fail "the autopilot never held after the crash"
  [ "$(end_mode)" = hold ] || fail "the autopilot left its hold (end mode $(end_mode))"
  [ "$(sent_after "$CSV2" -1)" = 0 ] || fail "the restarted dock_onboard sent setpoints"
  grep -q "final phase preflight" onboard2.txt || fail "the restarted mission left preflight"
  echo "SIL $CASE: ok - killed mid-approach; the autopilot held; the restarted dock_onboard sent nothing"
  grep -E "DO_SET_MODE|autopilot:|companion" sil.txt
  exit 0
fi

"$BENCH" serve "$SCENARIO" --base-port "$PORT" --camera geometric --duration-s 12 > sil.txt 2>&1 &
SIL_PID=$!
"$ONBOARD" onboard.yaml --duration-s 11.5 > onboard.txt 2>&1
RC=$?
wait $SIL_PID
CSV=$(ls logs/onboard-*.csv | head -1)
[ $RC -eq 0 ] || fail "dock_onboard exit $RC"
case $CASE in
  link_loss)
    T0=$(t_of "fault autopilot_link_loss begins") T1=$(t_of "fault autopilot_link_loss ends")
    [ -n "$T0" ] && [ -n "$T1" ] || fail "the link loss was not applied"
    TH=$(t_of "autopilot: hold (offboard loss")
    [ -n "$TH" ] || fail "no offboard-loss hold"
    awk -v a="$T0" -v b="$TH" -v c="$T1" 'BEGIN { exit !(a < b && b <= c) }' || fail "hold at $TH, not in the loss"
    [ "$(requests_after offboard "$T0")" = 0 ] || fail "OFFBOARD requested again after the loss"
    [ "$(sent_after "$CSV" "$T1")" = 0 ] || fail "setpoints streamed after the link returned"
    [ "$(sent_after "$CSV" -1 abort)" = 0 ] || fail "setpoints streamed in the abort (hand-over)"
    [ "$(end_mode)" = hold ] || fail "the autopilot is in $(end_mode), not in its hold"
    grep -q "final phase abort" onboard.txt || fail "the mission did not end in the hand-over"
    ;;
  takeover)
    T0=$(t_of "fault pilot_takeover")
    [ -n "$T0" ] || fail "the takeover was not applied"
    [ "$(requests_after offboard "$T0")" = 0 ] || fail "OFFBOARD requested after the takeover"
    [ "$(requests_after hold "$T0")" = 0 ] || fail "a hold requested after the takeover (the pilot has it)"
    [ "$(sent_after "$CSV" -1 abort)" = 0 ] || fail "setpoints streamed in the abort (hand-over)"
    # The next heartbeat (2 Hz) shows the mode: from then on nothing is streamed.
    [ "$(sent_after "$CSV" "$(awk -v a="$T0" 'BEGIN { print a + 0.6 }')")" = 0 ] ||
      fail "setpoints streamed after the takeover's heartbeat"
    [ "$(end_mode)" = position ] || fail "the autopilot is in $(end_mode), not the pilot's position mode"
    grep -q "final phase abort" onboard.txt || fail "the mission did not end in the hand-over"
    ;;
  imu_stop)
    T0=$(t_of "fault imu_stop begins") T1=$(t_of "fault imu_stop ends")
    [ -n "$T0" ] && [ -n "$T1" ] || fail "the IMU stop was not applied"
    TH=$(t_of "DO_SET_MODE hold from 1/191: accepted")
    [ -n "$TH" ] || fail "dock_onboard did not hand over to the autopilot's hold"
    awk -v a="$T0" -v b="$TH" -v c="$T1" 'BEGIN { exit !(a < b && b < c) }' || fail "hold asked at $TH"
    [ "$(requests_after offboard "$T0")" = 0 ] || fail "OFFBOARD requested after the IMU stop"
    [ "$(sent_after "$CSV" "$TH")" = 0 ] || fail "setpoints streamed after the hand-over"
    [ "$(end_mode)" = hold ] || fail "the autopilot is in $(end_mode), not in its hold"
    grep -q "failsafe: imu_stale: autopilot hold, streaming stopped" onboard.txt || fail "no IMU failsafe"
    ;;
  preflight_fails)
    grep -q "operator: start (waiting for preflight)" onboard.txt || fail "no start seen"
    grep -q "operator: start refused: preflight has not passed" onboard.txt || fail "the start was not refused"
    [ "$(requests_after '[a-z]*' -1)" = 0 ] || fail "a mode was requested"
    [ "$(sent_after "$CSV" -1)" = 0 ] || fail "setpoints streamed"
    grep -q "end at [0-9.]* s: 0 setpoints, mode position" sil.txt || fail "the autopilot got setpoints or left position mode"
    grep -q "final phase preflight" onboard.txt || fail "the mission left preflight"
    ;;
  *) echo "unknown case $CASE"; exit 2 ;;
esac
echo "SIL $CASE: ok"
grep -E "fault|DO_SET_MODE|autopilot:" sil.txt
grep -E "failsafe|refused|final phase" onboard.txt
exit 0
