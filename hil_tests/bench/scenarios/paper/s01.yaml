# SPDX-License-Identifier: MIT
name: paper-s01
description: stationary trial 1 of 12, h = 7 s
seed: 101
expect: docked
leader: {speed_mps: 0.0, start_s_m: 8.5}
follower:
  start: {along_m: 0.0, across_m: 5.0, below_m: 1.0}
wind: {mean_mps: 0.75, from_deg: 200}
mission: {observation_s: 5.0, horizon_s: 7.0}
