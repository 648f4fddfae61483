# SPDX-License-Identifier: MIT
name: paper-s11
description: stationary trial 11 of 12, h = 5 s
seed: 111
expect: docked
leader: {speed_mps: 0.0, start_s_m: 12.0}
follower:
  start: {along_m: -1.0, across_m: 3.0, below_m: 1.0}
wind: {mean_mps: 1.7, from_deg: 60}
mission: {observation_s: 5.0, horizon_s: 5.0}
