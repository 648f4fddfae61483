# SPDX-License-Identifier: MIT
name: paper-s07
description: stationary trial 7 of 12, h = 7 s
seed: 107
expect: docked
leader: {speed_mps: 0.0, start_s_m: 7.0}
follower:
  start: {along_m: -2.0, across_m: 5.0, below_m: 0.9}
wind: {mean_mps: 1.0, from_deg: 20}
mission: {observation_s: 5.0, horizon_s: 7.0}
