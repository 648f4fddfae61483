# SPDX-License-Identifier: MIT
campaign: float_leader
description: >-
  Issue 14's commit gate with the paper's fixed windows (10 s observation, horizon 7.5-9.5 s):
  the leader's receiver on RTK float for the whole mission. A development check
  (docs/results.md), 20 trials around paper-m08.
seed: 777
count: 20
base:
  name: float-leader
  expect: any
  duration_s: 45
  leader: {speed_mps: 0.5, start_s_m: 1.0}
  follower:
    start: {along_m: -1.0, across_m: 3.0, below_m: 1.0}
  mission: {observation_s: 10.0, horizon_s: 8.0}
  faults: [{kind: rtk_float, receiver: leader, at_s: 0.0, duration_s: 60.0}]
vary:
  leader.speed_mps: {uniform: [0.3, 0.65]}
  mission.horizon_s: {uniform: [7.5, 9.5]}
  wind.mean_mps: {uniform: [0.5, 2.0]}
  wind.from_deg: {uniform: [0, 360]}
  follower.start.along_m: {uniform: [-2.0, 2.0]}
