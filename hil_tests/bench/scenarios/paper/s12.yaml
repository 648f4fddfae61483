# SPDX-License-Identifier: MIT
name: paper-s12
description: stationary trial 12 of 12, h = 5 s
seed: 112
expect: docked
leader: {speed_mps: 0.0, start_s_m: 9.0}
follower:
  start: {along_m: 1.0, across_m: 3.5, below_m: 1.2}
wind: {mean_mps: 1.5, from_deg: 230}
mission: {observation_s: 5.0, horizon_s: 5.0}
