# SPDX-License-Identifier: MIT
name: paper-s08
description: stationary trial 8 of 12, h = 7 s
seed: 108
expect: docked
leader: {speed_mps: 0.0, start_s_m: 10.0}
follower:
  start: {along_m: 0.0, across_m: 6.5, below_m: 1.1}
wind: {mean_mps: 1.4, from_deg: 120}
mission: {observation_s: 5.0, horizon_s: 7.0}
