# SPDX-License-Identifier: MIT
name: stress-can-lossy
description: 30 % of CAN frames lost and 5 % corrupted in each direction
seed: 304
leader: {speed_mps: 0.5, start_s_m: 1.0}
can: {loss_prob: 0.3, corrupt_prob: 0.05}
mission: {observation_s: 10.0, horizon_s: 8.5}
