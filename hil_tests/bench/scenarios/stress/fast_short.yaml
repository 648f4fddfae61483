# SPDX-License-Identifier: MIT
name: stress-fast-short
description: leader at 1.5 m/s with a 4 s horizon on an 80 m line
seed: 309
leader: {speed_mps: 1.5, start_s_m: 2.0, span_m: 80.0}
mission: {observation_s: 4.0, horizon_s: 4.0}
