# SPDX-License-Identifier: MIT
# /etc/airdock/onboard.yaml: dock_onboard's configuration on the vehicle (a dpkg conffile: your
# edits survive upgrades). Every key, its unit, default and range: /usr/share/doc/airdock/config.md.
# Check it with: dock_onboard /etc/airdock/onboard.yaml --check-config
# This file as shipped: a PX4 autopilot on the Raspberry Pi's UART (TELEM2 at 921600), the RTK
# receiver on USB, the platform's fixes relayed over UDP, the gate on SocketCAN can0, no camera
# until it is calibrated. Set origin, hover thrust and the measured geometry before flying.
vehicle: {autopilot: px4, mode: offboard, sysid: 1, compid: 1, hover_thrust: 0.5}
limits: {tilt_max_deg: 34, thrust_min: 0.08, thrust_max: 0.95}
origin: {lat_deg: 0.0, lon_deg: 0.0, height_m: 0.0}
geofence: {north_min_m: -100, north_max_m: 100, east_min_m: -100, east_max_m: 100, up_max_m: 30}
camera:
  enabled: false
  # Once calibrated (dock_calibrate intrinsics, then extrinsics):
  # enabled: true
  # source: v4l2
  # device: /dev/video0
  # width: 1280
  # height: 720
  # calibration: /etc/airdock/camera.yaml
devices:
  autopilot: "serial:/dev/ttyAMA0:921600"
  gnss: "serial:/dev/ttyACM0:115200"
  leader_gnss: "udp:0.0.0.0:14600"
  command: "udp:127.0.0.1:14701"
  gate: "can:can0"
loop: {rate_hz: 100, clock: realtime}
log: {dir: /var/log/airdock}
