#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The real-time camera path of dock_onboard: dock_bench serve --realtime streams the rendered
# camera's frames on CLOCK_MONOTONIC (ports 24820-24829) and dock_onboard (loop.clock realtime)
# receives them on its camera thread and runs the AprilTag detector there, as it would a network
# camera's. Asserted: frames reached the detector and it found the tag, its observations reached
# the tag glue, no datagram was malformed, the loop kept running (ticks). Not asserted: docking,
# fusion (the tag_seen check) or frame drops: real time on a loaded machine (or under ASan, where
# the simulator falls behind the wall clock and the sensors' latencies stop being the world's)
# is not repeatable; they are printed.
# Every frame also goes into the raw log (log.camera_frames_every: 1): dock_replay --redetect must
# find in each logged frame exactly the corners the live camera thread found (bit-identical), and
# reproduce the run's outputs from the log.
# With MODE fly (test sil_latency_realtime) serve also sends the operator's start, the mission
# engages offboard and setpoints stream: dock_onboard's camera-to-setpoint latency (capture stamp
# and frame complete -> the first setpoint after the frame's tag was fed) must have been measured;
# its figures are printed (docs/results.md), not judged.
# FRAMES_LOGGED=0 in the environment: dock_onboard's default, no frame into the log (the
# latency a vehicle flies with; the re-detection check is then left out, the replay is not).
# usage: sil_realtime.sh <dock_bench> <dock_onboard> <dock_replay> <scenario.yaml> <workdir>
#                        [watch (default) | fly] [base port (24820)]
set -u
HERE=$(cd "$(dirname "$0")" && pwd)
BENCH=$1 ONBOARD=$2 REPLAY=$3 SCENARIO=$4 WORK=$5 MODE=${6:-watch} PORT=${7:-24820}
START=(--start-at-s -1)
[ "$MODE" = fly ] && START=()
rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK" || exit 1
# Two frames of socket buffer (dock_onboard raises it past net.core.rmem_max only as root).
# shellcheck source=frame_stream_env.sh
. "$HERE/frame_stream_env.sh"
if ! frame_stream_possible; then
  echo "SKIP: not root and net.core.rmem_max < $FRAME_STREAM_BUFFER_BYTES: no frame stream here"
  exit 77
fi
"$BENCH" serve "$SCENARIO" --base-port "$PORT" --realtime --write-config onboard.yaml \
  --config-only || { echo "FAIL: dock_bench serve wrote no config"; exit 1; }
grep -q "clock: realtime" onboard.yaml || { echo "FAIL: the config is not real time"; exit 1; }
FRAMES_LOGGED=${FRAMES_LOGGED:-1}
if [ "$FRAMES_LOGGED" != 0 ]; then
  sed -i 's/^log: {dir: logs}$/log: {dir: logs, camera_frames_every: 1}/' onboard.yaml
  grep -q "camera_frames_every: 1" onboard.yaml || { echo "FAIL: cannot set log.camera_frames_every"; exit 1; }
fi
# dock_onboard first: the simulator's first frames must find its socket bound.
"$ONBOARD" onboard.yaml --duration-s 6 > onboard.txt 2>&1 &
ONB=$!
sleep 0.5
"$BENCH" serve "$SCENARIO" --base-port "$PORT" --realtime "${START[@]}" --duration-s 6 \
  > sil.txt 2>&1
wait $ONB
RC=$?
fail() { echo "FAIL: $*"; echo "--- serve"; cat sil.txt; echo "--- dock_onboard"; cat onboard.txt; exit 1; }
[ $RC -eq 0 ] || fail "dock_onboard exit $RC"
grep -q "frame stream 640x480" onboard.txt || fail "no frame stream opened"
LINE=$(grep "^camera frames:" onboard.txt) || fail "no camera frames line"
read -r F T B < <(echo "$LINE" | awk '{print $3, $7, $(NF-2)}')
[ "$F" -gt 0 ] && [ "$T" -gt 0 ] || fail "frames $F, with the tag $T"
[ "$B" -eq 0 ] || fail "$B malformed datagrams"
OBS=$(sed -n 's/^camera: \([0-9]*\) tag observations.*/\1/p' onboard.txt)
[ "${OBS:-0}" -eq "$T" ] || fail "$T tags detected, ${OBS:-0} reached the tag glue"
grep -q "^end: [1-9][0-9]* ticks" onboard.txt || fail "the loop did not run"
# Camera-to-setpoint latency (printed, not judged: real time on a shared machine).
if [ "$MODE" = fly ]; then
  grep -q "^camera-to-setpoint latency: [1-9]" onboard.txt || fail "no camera-to-setpoint latency measured"
fi
ADLOG=$(ls logs/onboard-*.adlog | head -1)
if [ "$FRAMES_LOGGED" != 0 ]; then
  "$REPLAY" "$ADLOG" --expect "${ADLOG%.adlog}.csv" --redetect > replay.txt 2>&1 ||
    { cat replay.txt; fail "replay or re-detection differs"; }
  grep -q "redetected $F logged frames: $T tags as the run found them (bit-identical), 0 differ" \
    replay.txt || { cat replay.txt; fail "not every frame was logged and re-detected alike"; }
else
  "$REPLAY" "$ADLOG" --expect "${ADLOG%.adlog}.csv" > replay.txt 2>&1 ||
    { cat replay.txt; fail "replay differs"; }
fi
cat replay.txt
rm -f "$ADLOG"  # ~55 MB of images
echo "$LINE"
grep "^camera: " onboard.txt
grep "^camera-to-setpoint latency" onboard.txt
grep "^camera detector" onboard.txt
grep -o "preflight: rtk_fixed.*" onboard.txt | tail -1
grep "^end:" onboard.txt
grep "end at" sil.txt
exit 0
