# SPDX-License-Identifier: MIT
name: paper-s03
description: stationary trial 3 of 12, h = 7 s
seed: 103
expect: docked
leader: {speed_mps: 0.0, start_s_m: 11.0}
follower:
  start: {along_m: 1.0, across_m: 4.5, below_m: 0.8}
wind: {mean_mps: 1.8, from_deg: 280}
mission: {observation_s: 5.0, horizon_s: 7.0}
