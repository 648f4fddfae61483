# SPDX-License-Identifier: MIT
name: paper-m03
description: moving trial 3 of 15 (Table 1), leader 0.50 m/s, observation 10 s, h = 8.5 s
seed: 203
expect: docked
leader: {speed_mps: 0.5, start_s_m: 1.0}
follower:
  start: {along_m: -1.0, across_m: 3.0, below_m: 1.0}
wind: {mean_mps: 0.6, from_deg: 111}
mission: {observation_s: 10.0, horizon_s: 8.5}
