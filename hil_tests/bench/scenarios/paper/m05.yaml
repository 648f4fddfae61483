# SPDX-License-Identifier: MIT
name: paper-m05
description: moving trial 5 of 15 (Table 1), leader 0.58 m/s, observation 10 s, h = 8.5 s
seed: 205
expect: docked
leader: {speed_mps: 0.58, start_s_m: 1.0}
follower:
  start: {along_m: -1.0, across_m: 3.0, below_m: 1.0}
wind: {mean_mps: 1.0, from_deg: 185}
mission: {observation_s: 10.0, horizon_s: 8.5}
