# SPDX-License-Identifier: MIT
campaign: waves
description: >-
  A leader model for real lines (issue 15): the paper's moving trial m08 on a line with string
  waves of 4-8 cm at 0.5-1.2 Hz (the line's first three modes, world zipline.hpp) and a static
  sag of 0 - 1.2 m (a taut to a slack 17 m line), 3 x 3 x 3 cells, two draws each of the
  leader's speed (0.3-0.65 m/s, the paper's), the start along the line, the wind (0-2 m/s from
  any direction) and the follower's start. Nominal sensors and configuration (m08's); the flight
  code is never given the waves or the sag (the leader filter estimates the waves' variance).
base: paper/m08.yaml
seed: 1515
grid:
  leader.wave_amp_m: [0.04, 0.06, 0.08]
  leader.wave_freq_hz: [0.5, 0.85, 1.2]
  leader.sag_m: [0.0, 0.6, 1.2]
vary:
  leader.speed_mps: {uniform: [0.3, 0.65]}
  leader.start_s_m: {uniform: [1.0, 3.0]}
  wind.mean_mps: {uniform: [0.0, 2.0]}
  wind.from_deg: {uniform: [0, 360]}
  follower.start.along_m: {uniform: [-2.0, 1.0]}
  follower.start.across_m: {uniform: [2.5, 4.0]}
repeat: 2
