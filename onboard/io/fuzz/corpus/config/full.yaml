vehicle: {autopilot: ardupilot, mode: guided_nogps, sysid: 3, compid: 1, hover_thrust: 0.42}
limits: {tilt_max_deg: 30, thrust_min: 0.1, thrust_max: 0.9}
mission: {max_attempts: 2, observe_min_s: 3, observe_max_s: 20, horizon_min_s: 3, horizon_max_s: 10, bar_yaw_deg: 90}
geofence: {north_min_m: -50, north_max_m: 60, east_min_m: -40, east_max_m: 40, up_max_m: 25}
origin: {lat_deg: 40.82, lon_deg: -96.70, height_m: 350}
camera: {enabled: false, device: /dev/video0, width: 1280, height: 720, fps: 30}
devices: {autopilot: "serial:/dev/ttyACM0:921600", gnss: "serial:/dev/ttyUSB0:115200", leader_gnss: "udp:0.0.0.0:14600"}
loop: {rate_hz: 100, heartbeat_timeout_s: 1.5, autopilot_wait_s: 10}
log: {dir: logs}
