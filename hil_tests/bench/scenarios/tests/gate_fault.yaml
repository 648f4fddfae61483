# SPDX-License-Identifier: MIT
name: test-gate-fault
description: bench test - the gate's load cell disconnects during the approach; the gate reports
  a fault and the follower aborts to a safe hover
seed: 15
duration_s: 25
expect: abort
leader: {speed_mps: 0.0, start_s_m: 8.5}
follower:
  start: {along_m: 0.0, across_m: 4.0, below_m: 1.0}
wind: {mean_mps: 1.0, from_deg: 250}
mission: {observation_s: 4.0, horizon_s: 7.0, handover_s: 1.0}
fault: {gate: load_cell_disconnected, time_s: 8.0}
