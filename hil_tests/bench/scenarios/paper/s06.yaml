# SPDX-License-Identifier: MIT
name: paper-s06
description: stationary trial 6 of 12, h = 7 s
seed: 106
expect: docked
leader: {speed_mps: 0.0, start_s_m: 8.5}
follower:
  start: {along_m: 2.0, across_m: 4.0, below_m: 1.0}
wind: {mean_mps: 1.6, from_deg: 90}
mission: {observation_s: 5.0, horizon_s: 7.0}
