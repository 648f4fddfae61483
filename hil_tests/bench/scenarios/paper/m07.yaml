# SPDX-License-Identifier: MIT
name: paper-m07
description: moving trial 7 of 15 (Table 1), leader 0.65 m/s, observation 10 s, h = 8.5 s
seed: 207
expect: docked
leader: {speed_mps: 0.65, start_s_m: 1.0}
follower:
  start: {along_m: -1.0, across_m: 3.0, below_m: 1.0}
wind: {mean_mps: 1.3, from_deg: 259}
mission: {observation_s: 10.0, horizon_s: 8.5}
