# SPDX-License-Identifier: MIT
name: paper-m06
description: moving trial 6 of 15 (Table 1), leader 0.57 m/s, observation 10 s, h = 9.5 s
seed: 206
expect: docked
leader: {speed_mps: 0.57, start_s_m: 1.0}
follower:
  start: {along_m: -1.0, across_m: 3.0, below_m: 1.0}
wind: {mean_mps: 0.8, from_deg: 222}
mission: {observation_s: 10.0, horizon_s: 9.5}
