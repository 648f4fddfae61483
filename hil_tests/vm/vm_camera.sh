#!/bin/sh
# SPDX-License-Identifier: MIT
# The camera VM's batch, run as /run.sh (its own boot, apart from the CAN batch, so the CAN boot
# neither loads the video modules nor carries OpenCV's libraries). Loads the vivid virtual V4L2
# driver and its dependencies in the order vm_kernel.sh found (/lib/modules/video/order), then runs
# against the real /dev/video0:
#   io_camera_test's CameraV4l2.* cases (GoogleTest lines "[       OK ] CameraV4l2.<name>")
#   VmCamera.DockOnboardV4l2: dock_onboard with camera.source v4l2 against fake_autopilot
# Each case prints its result as vm_batch.sh's do; vm_case.sh reads them from the console.
# The guest's uptime when the batch starts: kernel boot + initramfs unpack (docs/results/io.md).
echo "AIRDOCK_VM batch start at uptime $(cut -d' ' -f1 /proc/uptime) s"
rc=0
case_result() { # name status
  if [ "$2" = 0 ]; then echo "AIRDOCK_CASE $1 PASS"; else echo "AIRDOCK_CASE $1 FAIL"; rc=1; fi
}

# vivid: three instances, each a video capture node only (node_types bit 0) with one input of the
# webcam type (input_types 0: discrete sizes and frame intervals as a USB webcam enumerates them):
# /dev/video0 for the cases; /dev/video1 and /dev/video2 to be unplugged (vivid's "Disconnect"
# control, gone for good after it) under CameraCapture and under dock_onboard.
ok=1
for m in $(cat /lib/modules/video/order); do
  args=""
  [ "$m" = vivid ] &&
    args="n_devs=3 node_types=0x1,0x1,0x1 num_inputs=1,1,1 input_types=0,0,0 vid_cap_nr=0,1,2"
  # shellcheck disable=SC2086
  insmod "/lib/modules/video/$m.ko" $args || { echo "AIRDOCK_VM insmod $m failed"; ok=0; }
done
nodes_ok() { [ -c /dev/video0 ] && [ -c /dev/video1 ] && [ -c /dev/video2 ]; }
for _ in 1 2 3 4 5 6 7 8 9 10; do nodes_ok && break; sleep 0.2; done
nodes_ok || { echo "AIRDOCK_VM no /dev/video0..2 after loading vivid"; ok=0; }
echo "AIRDOCK_VM video: $(cat /sys/class/video4linux/video0/name 2>/dev/null)"

if [ "$ok" = 1 ] && [ -x /bin/io_camera_test ]; then
  AIRDOCK_TEST_V4L2_DEVICE=/dev/video0 AIRDOCK_TEST_V4L2_UNPLUG_DEVICE=/dev/video1 \
    io_camera_test --gtest_color=no \
    --gtest_filter='CameraV4l2.*' || rc=1
fi
# dock_onboard, camera.source v4l2 on vivid's /dev/video0 at 640x480 @ 25 Hz (vivid's fastest rate
# at that size), against fake_autopilot over UDP loopback for 4 s. The preflight must report the
# camera and the end line must count frames through the AprilTag detector (vivid shows test
# patterns, no tag: 0 with the tag is expected).
if [ "$ok" = 1 ] && [ -x /bin/dock_onboard ] && [ -x /bin/fake_autopilot ] && [ -x /bin/v4l2_press ]; then
  mkdir -p /tmp/onboard && cd /tmp/onboard || exit 1
  cat >onboard.yaml <<EOC
vehicle: {autopilot: px4, sysid: 1, compid: 1}
origin: {lat_deg: 40.82, lon_deg: -96.70, height_m: 350}
devices: {autopilot: "udp:127.0.0.1:24540", command: "udp:127.0.0.1:24701"}
loop: {rate_hz: 50, autopilot_wait_s: 3.0, heartbeat_timeout_s: 2.0}
log: {dir: logs}
camera: {enabled: true, source: v4l2, device: /dev/video0, width: 640, height: 480, fps: 25,
         calibration: /etc/airdock/vivid_calibration.yaml}
EOC
  fake_autopilot 24540 24580 30 >fake.txt 2>&1 &
  fake=$!
  dock_onboard onboard.yaml --duration-s 4 >onboard.txt 2>&1
  orc=$?
  kill "$fake" 2>/dev/null
  wait "$fake" 2>/dev/null
  sed 's/^/dock_onboard| /' onboard.txt | grep -v '^dock_onboard| \[.*\] ' | head -40
  grep 'camera frames:' onboard.txt
  frames=$(sed -n 's/^camera frames: \([0-9]*\) through the detector.*/\1/p' onboard.txt)
  st=0
  [ "$orc" = 0 ] || { echo "AIRDOCK_VM dock_onboard exit $orc (want 0)"; st=1; }
  grep -q '^  camera       /dev/video0 640x480 @ 25 Hz ok' onboard.txt ||
    { echo "AIRDOCK_VM no camera preflight line"; st=1; }
  [ -n "$frames" ] && [ "$frames" -gt 0 ] ||
    { echo "AIRDOCK_VM no frames through the detector (${frames:-no count line})"; st=1; }
  case_result VmCamera.DockOnboardV4l2 $st
  # A rate the device does not run at, and a missing device: exit 3 with the specific error.
  st=0
  sed 's/fps: 25/fps: 30/' onboard.yaml >rate.yaml
  sed 's#/dev/video0#/dev/video7#' onboard.yaml >nodev.yaml
  dock_onboard rate.yaml --duration-s 1 >rate.txt 2>&1
  erc=$?
  grep 'dock_onboard: camera' rate.txt
  [ "$erc" = 3 ] && grep -q 'camera runs at another frame rate than configured (configured 640x480 @ 30 Hz)' rate.txt || st=1
  dock_onboard nodev.yaml --duration-s 1 >nodev.txt 2>&1
  erc2=$?
  grep 'dock_onboard: camera' nodev.txt
  [ "$erc2" = 3 ] && grep -q 'cannot open the camera device (No such file or directory)' nodev.txt || st=1
  [ "$st" = 0 ] || echo "AIRDOCK_VM dock_onboard camera errors: exit $erc / $erc2 (want 3 / 3)"
  case_result VmCamera.DockOnboardV4l2Errors $st
  # The camera unplugged 1 s after dock_onboard reports it running (its "realtime" line; loading
  # OpenCV's libraries under TCG takes seconds), in a 10 s run (/dev/video2's Disconnect):
  # dock_onboard carries on to its end (exit 0), counts the failed grabs and backs off (10 a
  # second, not a spinning thread). The run's clock starts before that line: under ASan in the
  # TCG guest the start took about 5 s, and a 6 s run ended before the unplug.
  sed 's#/dev/video0#/dev/video2#' onboard.yaml >unplug.yaml
  fake_autopilot 24540 24580 30 >fake2.txt 2>&1 &
  fake=$!
  dock_onboard unplug.yaml --duration-s 10 >unplug.txt 2>&1 &
  onb=$!
  for _ in $(seq 100); do grep -q realtime unplug.txt && break; sleep 0.1; done
  sleep 1
  kill -0 "$onb" 2>/dev/null || echo "AIRDOCK_VM dock_onboard ended before the unplug"
  v4l2_press /dev/video2 Disconnect >press.txt 2>&1
  prc=$?
  wait "$onb"
  urc=$?
  kill "$fake" 2>/dev/null
  wait "$fake" 2>/dev/null
  grep -E '^camera (frames|grab failures):' unplug.txt
  uframes=$(sed -n 's/^camera frames: \([0-9]*\) through the detector.*/\1/p' unplug.txt)
  fails=$(sed -n 's/^camera grab failures: \([0-9]*\).*/\1/p' unplug.txt)
  st=0
  [ "$prc" = 0 ] || { echo "AIRDOCK_VM could not press vivid's Disconnect"; cat press.txt; st=1; }
  [ "$urc" = 0 ] || { echo "AIRDOCK_VM dock_onboard exit $urc after the unplug (want 0)"; st=1; }
  [ -n "$uframes" ] && [ "$uframes" -gt 0 ] || { echo "AIRDOCK_VM no frames before the unplug"; st=1; }
  # at most ~9 s unplugged at 100 ms a retry: about 90; a spinning thread would count millions.
  [ -n "$fails" ] && [ "$fails" -ge 1 ] && [ "$fails" -le 150 ] ||
    { echo "AIRDOCK_VM grab failures '${fails}' (want 1..150)"; st=1; }
  # ... and the operator was told while it happened, not only in the end report.
  grep -q '^\[[0-9.]*\] camera: [0-9]* grabs failed so far (device /dev/video2)' unplug.txt ||
    { echo "AIRDOCK_VM no in-flight warning of the failing camera"; st=1; }
  case_result VmCamera.DockOnboardV4l2Unplugged $st
  cd / || exit 1
fi
echo "AIRDOCK_VM batch end at uptime $(cut -d' ' -f1 /proc/uptime) s"
if [ "$ok" = 1 ]; then echo "AIRDOCK_VM_BATCH ok"; else echo "AIRDOCK_VM_BATCH failed"; rc=1; fi
exit 0
