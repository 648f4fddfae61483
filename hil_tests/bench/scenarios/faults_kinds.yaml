# SPDX-License-Identifier: MIT
campaign: faults_kinds
description: >-
  Every fault kind of the timeline (docs/bench.md, Faults) injected into the moving bench test
  (0.65 m/s, h = 7.5 s), once mid-approach (1 s into it, for 2 s) and once over the contact
  (7 s into it, for 3 s): what the flight code did about each (docs/results.md). The fault
  campaign proper (type x phase x duration, 1200 trials) is faults.yaml.
base:
  name: faults_kinds
  seed: 12
  duration_s: 35
  leader: {speed_mps: 0.65, start_s_m: 1.0}
  follower:
    start: {along_m: 0.0, across_m: 3.0, below_m: 1.0}
  wind: {mean_mps: 1.0, from_deg: 100}
  mission: {observation_s: 6.0, horizon_s: 7.5}
grid:
  faults:
    - [{kind: gnss_outage, receiver: leader, phase: approach, after_s: 1.0, duration_s: 2.0}]
    - [{kind: gnss_outage, receiver: leader, phase: approach, after_s: 7.0, duration_s: 3.0}]
    - [{kind: gnss_outage, receiver: follower, phase: approach, after_s: 1.0, duration_s: 2.0}]
    - [{kind: gnss_outage, receiver: follower, phase: approach, after_s: 7.0, duration_s: 3.0}]
    - [{kind: gnss_outage, receiver: both, phase: approach, after_s: 1.0, duration_s: 2.0}]
    - [{kind: gnss_outage, receiver: both, phase: approach, after_s: 7.0, duration_s: 3.0}]
    - [{kind: rtk_float, receiver: leader, phase: approach, after_s: 1.0, duration_s: 2.0}]
    - [{kind: rtk_float, receiver: leader, phase: approach, after_s: 7.0, duration_s: 3.0}]
    - [{kind: rtk_float, receiver: follower, phase: approach, after_s: 1.0, duration_s: 2.0}]
    - [{kind: rtk_float, receiver: follower, phase: approach, after_s: 7.0, duration_s: 3.0}]
    - [{kind: false_fix, receiver: leader, phase: approach, after_s: 1.0, duration_s: 2.0}]
    - [{kind: false_fix, receiver: leader, phase: approach, after_s: 7.0, duration_s: 3.0}]
    - [{kind: false_fix, receiver: follower, phase: approach, after_s: 1.0, duration_s: 2.0}]
    - [{kind: false_fix, receiver: follower, phase: approach, after_s: 7.0, duration_s: 3.0}]
    - [{kind: camera_blackout, phase: approach, after_s: 1.0, duration_s: 2.0}]
    - [{kind: camera_blackout, phase: approach, after_s: 7.0, duration_s: 3.0}]
    - [{kind: can_loss, phase: approach, after_s: 1.0, duration_s: 2.0}]
    - [{kind: can_loss, phase: approach, after_s: 7.0, duration_s: 3.0}]
    - [{kind: can_delay, delay_ms: 200, phase: approach, after_s: 1.0, duration_s: 2.0}]
    - [{kind: can_delay, delay_ms: 200, phase: approach, after_s: 7.0, duration_s: 3.0}]
    - [{kind: servo_slow, factor: 5, phase: approach, after_s: 1.0, duration_s: 2.0}]
    - [{kind: servo_slow, factor: 5, phase: approach, after_s: 7.0, duration_s: 3.0}]
    - [{kind: servo_stuck, phase: approach, after_s: 1.0, duration_s: 2.0}]
    - [{kind: servo_stuck, phase: approach, after_s: 7.0, duration_s: 3.0}]
    - [{kind: load_cell_stuck, phase: approach, after_s: 1.0, duration_s: 2.0}]
    - [{kind: load_cell_stuck, phase: approach, after_s: 7.0, duration_s: 3.0}]
    - [{kind: load_cell_disconnected, phase: approach, after_s: 1.0, duration_s: 2.0}]
    - [{kind: load_cell_disconnected, phase: approach, after_s: 7.0, duration_s: 3.0}]
    - [{kind: gate_silent, phase: approach, after_s: 1.0, duration_s: 2.0}]
    - [{kind: gate_silent, phase: approach, after_s: 7.0, duration_s: 3.0}]
    - [{kind: autopilot_link_loss, phase: approach, after_s: 1.0, duration_s: 2.0}]
    - [{kind: autopilot_link_loss, phase: approach, after_s: 7.0, duration_s: 3.0}]
    - [{kind: imu_stop, phase: approach, after_s: 1.0, duration_s: 2.0}]
    - [{kind: imu_stop, phase: approach, after_s: 7.0, duration_s: 3.0}]
    - [{kind: pilot_takeover, phase: approach, after_s: 1.0, duration_s: 2.0}]
    - [{kind: pilot_takeover, phase: approach, after_s: 7.0, duration_s: 3.0}]
