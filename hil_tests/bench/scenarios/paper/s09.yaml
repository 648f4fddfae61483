# SPDX-License-Identifier: MIT
name: paper-s09
description: stationary trial 9 of 12, h = 7 s (the largest separation)
seed: 109
expect: docked
leader: {speed_mps: 0.0, start_s_m: 8.5}
follower:
  start: {along_m: 1.5, across_m: 8.0, below_m: 1.5}
wind: {mean_mps: 1.2, from_deg: 260}
mission: {observation_s: 5.0, horizon_s: 7.0}
