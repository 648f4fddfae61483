# SPDX-License-Identifier: MIT
# SIL failsafe test (hil_tests/sil/test/sil_failsafe.sh, docs/sil.md): tests/stationary.yaml with
# autopilot link lost for 0.7 s while observing.
name: sil-link_loss
description: SIL failsafe - autopilot link lost for 0.7 s while observing
seed: 11
duration_s: 30
leader: {speed_mps: 0.0, start_s_m: 8.5}
follower:
  start: {along_m: 0.5, across_m: 4.0, below_m: 1.0}
wind: {mean_mps: 1.0, from_deg: 250}
mission: {observation_s: 4.0, horizon_s: 7.0, handover_s: 1.0}
faults:
  # 0.7 s without MAVLink either way: longer than COM_OF_LOSS_T (the autopilot holds), shorter
  # (with the 2 Hz heartbeat's phase) than dock_onboard's 1.5 s heartbeat timeout, so that
  # dock_onboard sees the link return; nothing may re-engage then.
  - {kind: autopilot_link_loss, phase: observe, after_s: 1.0, duration_s: 0.7}
