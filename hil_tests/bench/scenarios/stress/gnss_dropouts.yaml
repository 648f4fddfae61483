# SPDX-License-Identifier: MIT
name: stress-gnss-dropouts
description: RTK dropout bursts of 2-5 s every ~5 s (both receivers)
seed: 302
leader: {speed_mps: 0.5, start_s_m: 1.0}
gnss: {dropout_rate_hz: 0.2, dropout_min_s: 2.0, dropout_max_s: 5.0}
mission: {observation_s: 10.0, horizon_s: 8.5}
