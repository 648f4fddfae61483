# SPDX-License-Identifier: MIT
name: stress-gnss-latency
description: RTK latency 300-500 ms (a slow telemetry radio)
seed: 303
leader: {speed_mps: 0.65, start_s_m: 1.0}
gnss: {latency_min_s: 0.3, latency_max_s: 0.5}
mission: {observation_s: 10.0, horizon_s: 7.5}
