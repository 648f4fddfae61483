# SPDX-License-Identifier: MIT
name: paper-s04
description: stationary trial 4 of 12, h = 7 s
seed: 104
expect: docked
leader: {speed_mps: 0.0, start_s_m: 4.0}
follower:
  start: {along_m: 0.5, across_m: 6.0, below_m: 1.0}
wind: {mean_mps: 0.9, from_deg: 310}
mission: {observation_s: 5.0, horizon_s: 7.0}
