# SPDX-License-Identifier: MIT
campaign: field
description: >-
  The held-out headline (issue 13): 500 trials around the paper's conditions and the envelope up to
  1.5 m/s - stationary and moving leaders (0.3-1.5 m/s), the paper's fixed windows and automatic
  ones, horizons 5-9.5 s, wind 0-4 m/s from any direction with 10-30 % turbulence, any line
  heading, scattered starts, thrust map -10..+5 % - with realistic sensors (realism.hpp) and the
  flight code's configuration drawn from its measurement errors (config_error.hpp). A 60 m line
  (same models, sag scaled to 2 % of the span) so that 1.5 m/s over a 10 s window and a 9.5 s
  horizon fits. This file's seed is for reproducibility; the headline figure comes from a fresh
  --seed that was never tuned with (docs/results.md names it).
seed: 9090
count: 500
base:
  name: field
  expect: any
  duration_s: 60
  sensors: realistic
  config_error: realistic
  leader: {span_m: 60.0, sag_m: 1.2}
vary:
  leader.speed_mps: {choice: [0.0, 0.0, 0.3, 0.45, 0.65, 0.65, 0.8, 1.0, 1.25, 1.5]}
  leader.start_s_m: {uniform: [2.0, 10.0]}
  leader.line_heading_deg: {uniform: [0, 360]}
  mission.observation_s: {choice: [4.0, 5.0, 10.0, auto]}
  mission.horizon_s: {uniform: [5.0, 9.5]}
  wind.mean_mps: {uniform: [0.0, 4.0]}
  wind.from_deg: {uniform: [0, 360]}
  wind.turbulence_frac: {uniform: [0.1, 0.3]}
  follower.start.along_m: {uniform: [-2.0, 2.0]}
  follower.start.across_m: {uniform: [2.5, 5.0]}
  follower.start.below_m: {uniform: [0.5, 1.5]}
  follower.thrust_scale: {uniform: [0.9, 1.05]}
