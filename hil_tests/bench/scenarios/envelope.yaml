# SPDX-License-Identifier: MIT
campaign: envelope
description: >-
  Beyond the paper: leader 0.3-3 m/s x horizon 4-10 s x wind 0-6 m/s (96 cells). A 3 m/s leader
  over a 10 s horizon needs more than the test range's 17 m, so this set uses a hypothetical 80 m
  line (same sag, bob and swing models) and a 4 s observation. The wind blows from a direction
  drawn per cell, uniformly over the compass (it was from 270 deg, a cross wind, in every cell).
base:
  name: envelope
  expect: any
  duration_s: 45
  leader: {span_m: 80.0, start_s_m: 2.0}
  follower:
    start: {along_m: 0.0, across_m: 3.0, below_m: 1.0}
  mission: {observation_s: 4.0}
grid:
  leader.speed_mps: [0.3, 0.65, 1.0, 1.5, 2.0, 3.0]
  mission.horizon_s: [4.0, 6.0, 8.0, 10.0]
  wind.mean_mps: [0.0, 2.0, 4.0, 6.0]
vary:
  wind.from_deg: {uniform: [0.0, 360.0]}
