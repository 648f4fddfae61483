# SPDX-License-Identifier: MIT
name: paper-s10
description: stationary trial 10 of 12, h = 5 s
seed: 110
expect: docked
leader: {speed_mps: 0.0, start_s_m: 5.0}
follower:
  start: {along_m: 0.0, across_m: 3.5, below_m: 0.8}
wind: {mean_mps: 0.8, from_deg: 300}
mission: {observation_s: 5.0, horizon_s: 5.0}
