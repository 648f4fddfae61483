# SPDX-License-Identifier: MIT
name: test-moving-065
description: bench test - dock with the platform moving at 0.65 m/s (h = 7.5 s)
seed: 12
duration_s: 35
expect: docked
leader: {speed_mps: 0.65, start_s_m: 1.0}
follower:
  start: {along_m: 0.0, across_m: 3.0, below_m: 1.0}
wind: {mean_mps: 1.0, from_deg: 100}
mission: {observation_s: 6.0, horizon_s: 7.5}
