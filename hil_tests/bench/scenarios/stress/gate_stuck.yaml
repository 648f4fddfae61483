# SPDX-License-Identifier: MIT
name: stress-gate-stuck
description: the load cell reading freezes 6 s in (the gate must fault, not close)
seed: 310
leader: {speed_mps: 0.5, start_s_m: 1.0}
fault: {gate: load_cell_stuck, time_s: 6.0}
mission: {observation_s: 10.0, horizon_s: 8.5}
