# SPDX-License-Identifier: MIT
name: test-miss-goaround
description: >-
  bench test - the zipline operator doubles the speed 1.2 s before the planned contact (no
  estimator can foresee it): the follower misses, flies the go-around and holds a hover clear of
  the platform (one attempt only)
seed: 14
duration_s: 30
expect: missed_hover
leader: {speed_mps: 0.3, start_s_m: 1.0, speed2_mps: 1.2, speed2_time_s: 14.8}
follower:
  start: {along_m: 0.0, across_m: 3.0, below_m: 1.0}
wind: {mean_mps: 0.5, from_deg: 0}
mission: {observation_s: 5.0, horizon_s: 7.0, max_attempts: 1}
