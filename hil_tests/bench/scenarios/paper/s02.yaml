# SPDX-License-Identifier: MIT
name: paper-s02
description: stationary trial 2 of 12, h = 7 s
seed: 102
expect: docked
leader: {speed_mps: 0.0, start_s_m: 6.0}
follower:
  start: {along_m: -1.0, across_m: 5.5, below_m: 1.2}
wind: {mean_mps: 1.1, from_deg: 250}
mission: {observation_s: 5.0, horizon_s: 7.0}
