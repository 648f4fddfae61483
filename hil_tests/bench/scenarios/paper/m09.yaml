# SPDX-License-Identifier: MIT
name: paper-m09
description: moving trial 9 of 15 (Table 1), leader 0.65 m/s, observation 10 s, h = 7.5 s
seed: 209
expect: docked
leader: {speed_mps: 0.65, start_s_m: 1.0}
follower:
  start: {along_m: -1.0, across_m: 3.0, below_m: 1.0}
wind: {mean_mps: 0.7, from_deg: 333}
mission: {observation_s: 10.0, horizon_s: 7.5}
