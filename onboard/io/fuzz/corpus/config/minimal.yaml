vehicle:
  autopilot: px4
origin:
  lat_deg: 47.39
  lon_deg: 8.54
  height_m: 488
devices:
  autopilot: "udp:0.0.0.0:14540"
