# SPDX-License-Identifier: MIT
# SIL failsafe test (hil_tests/sil/test/sil_failsafe.sh, docs/sil.md): tests/stationary.yaml with
# companion restart mid-approach (no fault in the scenario).
name: sil-restart
description: SIL failsafe - companion restart mid-approach (no fault in the scenario)
seed: 11
duration_s: 30
leader: {speed_mps: 0.0, start_s_m: 8.5}
follower:
  start: {along_m: 0.5, across_m: 4.0, below_m: 1.0}
wind: {mean_mps: 1.0, from_deg: 250}
mission: {observation_s: 4.0, horizon_s: 7.0, handover_s: 1.0}
faults: []   # the SIL test kills dock_onboard mid-approach and starts it again
