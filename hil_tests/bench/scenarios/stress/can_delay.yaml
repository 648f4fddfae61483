# SPDX-License-Identifier: MIT
name: stress-can-delay
description: CAN frames delayed 150 ms (+ up to 50 ms jitter) each way
seed: 305
leader: {speed_mps: 0.5, start_s_m: 1.0}
can: {delay_ms: 150, jitter_ms: 50}
mission: {observation_s: 10.0, horizon_s: 8.5}
