# SPDX-License-Identifier: MIT
name: paper-m01
description: moving trial 1 of 15 (Table 1), leader 0.31 m/s, observation 10 s, h = 8.5 s
seed: 201
expect: docked
leader: {speed_mps: 0.31, start_s_m: 1.0}
follower:
  start: {along_m: -1.0, across_m: 3.0, below_m: 1.0}
wind: {mean_mps: 0.9, from_deg: 37}
mission: {observation_s: 10.0, horizon_s: 8.5}
