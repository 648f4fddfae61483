# SPDX-License-Identifier: MIT
name: test-wind5
description: bench test - dock with a stationary platform in a constant 5 m/s wind (no gusts)
seed: 13
duration_s: 30
expect: docked
leader: {speed_mps: 0.0, start_s_m: 8.5}
follower:
  start: {along_m: 0.0, across_m: 4.0, below_m: 1.0}
wind: {mean_mps: 5.0, from_deg: 270, turbulence_frac: 0.0}
mission: {observation_s: 4.0, horizon_s: 7.0, handover_s: 1.0}
