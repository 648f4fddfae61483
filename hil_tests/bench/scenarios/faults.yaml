# SPDX-License-Identifier: MIT
campaign: faults
description: >-
  The fault campaign of issue 14: every fault kind of the timeline (docs/bench.md, Faults; the
  GNSS faults on each receiver and both) x the mission phase it hits (1 s into the observation,
  0.5 s into the approach, 6.2 s into it = the terminal rise, on the capture, 0.3 s into the
  ramp-down) x its duration (0.3 s glitch, 1.5 s, 5 s) over the paper's conditions (stationary
  and 0.65 m/s on the 17 m line) and the field's (realistic sensors and configuration errors,
  1.0 and 1.5 m/s on the 60 m line, wind 2-3 m/s): 4 x 20 x 5 x 3 = 1200 trials. The judge's
  verdicts by fault and phase go to faults_by_phase.md / .csv. A fault whose phase is never
  reached (no capture, say) never begins: the table counts those apart.
seed: 14
base:
  name: faults
  expect: any
  duration_s: 45
conditions:
  # The paper's stationary trials: h = 7 s, 5 s observation, wind 0.75-1.8 m/s (docs/bench.md).
  paper_stationary:
    leader: {speed_mps: 0.0, start_s_m: 8.0}
    mission: {observation_s: 5.0, horizon_s: 7.0}
    wind: {mean_mps: 1.2}
  # The paper's moving trials at 0.65 m/s, h = 7.5 s (6 s of observation: fits the 17 m line).
  paper_moving:
    leader: {speed_mps: 0.65, start_s_m: 1.0}
    mission: {observation_s: 6.0, horizon_s: 7.5}
    wind: {mean_mps: 1.1}
  # The field campaign's conditions (field.yaml): realistic sensors, configuration errors, the
  # 60 m line, a faster leader and more wind.
  field_moving:
    sensors: realistic
    config_error: realistic
    leader: {speed_mps: 1.0, start_s_m: 4.0, span_m: 60.0, sag_m: 1.2}
    mission: {observation_s: 5.0, horizon_s: 7.0}
    wind: {mean_mps: 3.0, turbulence_frac: 0.2}
  field_fast:
    sensors: realistic
    config_error: realistic
    leader: {speed_mps: 1.5, start_s_m: 4.0, span_m: 60.0, sag_m: 1.2}
    mission: {observation_s: 5.0, horizon_s: 7.0}
    wind: {mean_mps: 2.0, turbulence_frac: 0.2}
vary:
  wind.from_deg: {uniform: [0, 360]}
  follower.start.along_m: {uniform: [-1.0, 1.0]}
  follower.start.across_m: {uniform: [2.5, 4.0]}
  follower.start.below_m: {uniform: [0.8, 1.3]}
fault_grid:
  faults:
    - {kind: gnss_outage, receiver: leader}
    - {kind: gnss_outage, receiver: follower}
    - {kind: gnss_outage, receiver: both}
    - {kind: rtk_float, receiver: leader}
    - {kind: rtk_float, receiver: follower}
    - {kind: rtk_float, receiver: both}
    - {kind: false_fix, receiver: leader, offset_m: 0.3}
    - {kind: false_fix, receiver: follower, offset_m: 0.3}
    - {kind: false_fix, receiver: both, offset_m: 0.3}
    - {kind: camera_blackout}
    - {kind: can_loss}
    - {kind: can_delay, delay_ms: 200}
    - {kind: servo_slow, factor: 5}
    - {kind: servo_stuck}
    - {kind: load_cell_stuck}
    - {kind: load_cell_disconnected}
    - {kind: gate_silent}
    - {kind: autopilot_link_loss}
    - {kind: imu_stop}
    - {kind: pilot_takeover}
  triggers:
    - {phase: observe, after_s: 1.0}
    - {phase: approach, after_s: 0.5}
    - {phase: approach, after_s: 6.2}
    - {phase: captured, after_s: 0.0}
    - {phase: ramp_down, after_s: 0.3}
  duration_s: [0.3, 1.5, 5.0]
