# SPDX-License-Identifier: MIT
name: paper-s05
description: stationary trial 5 of 12, h = 7 s
seed: 105
expect: docked
leader: {speed_mps: 0.0, start_s_m: 13.0}
follower:
  start: {along_m: -0.5, across_m: 5.0, below_m: 1.4}
wind: {mean_mps: 1.3, from_deg: 180}
mission: {observation_s: 5.0, horizon_s: 7.0}
