# SPDX-License-Identifier: MIT
name: paper-m04
description: moving trial 4 of 15 (Table 1), leader 0.48 m/s, observation 10 s, h = 9.5 s
seed: 204
expect: docked
leader: {speed_mps: 0.48, start_s_m: 1.0}
follower:
  start: {along_m: -1.0, across_m: 3.0, below_m: 1.0}
wind: {mean_mps: 1.5, from_deg: 148}
mission: {observation_s: 10.0, horizon_s: 9.5}
