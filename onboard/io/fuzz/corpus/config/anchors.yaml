vehicle: &a {autopilot: px4}
origin: *a
devices: [1, 2]
