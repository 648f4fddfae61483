# SPDX-License-Identifier: MIT
name: test-stationary
description: bench test - dock with a stationary platform (h = 7 s, light wind)
seed: 11
duration_s: 30
expect: docked
leader: {speed_mps: 0.0, start_s_m: 8.5}
follower:
  start: {along_m: 0.5, across_m: 4.0, below_m: 1.0}
wind: {mean_mps: 1.0, from_deg: 250}
mission: {observation_s: 4.0, horizon_s: 7.0, handover_s: 1.0}
