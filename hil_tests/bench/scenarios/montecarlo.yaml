# SPDX-License-Identifier: MIT
campaign: montecarlo
description: >-
  Monte Carlo around the paper's moving trials: leader 0.3-0.65 m/s, 10 s observation, horizon
  7.5-9.5 s, wind 0.5-2 m/s from any direction, starts scattered, thrust map +-5 %.
seed: 4242
count: 500
base: paper/m08.yaml
vary:
  leader.speed_mps: {uniform: [0.3, 0.65]}
  mission.horizon_s: {uniform: [7.5, 9.5]}
  wind.mean_mps: {uniform: [0.5, 2.0]}
  wind.from_deg: {uniform: [0, 360]}
  follower.start.along_m: {uniform: [-2.0, 2.0]}
  follower.start.across_m: {uniform: [2.5, 4.0]}
  follower.start.below_m: {uniform: [0.7, 1.5]}
  follower.thrust_scale: {uniform: [0.95, 1.05]}
