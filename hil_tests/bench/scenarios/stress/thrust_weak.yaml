# SPDX-License-Identifier: MIT
name: stress-thrust-weak
description: the motors give 80 % of the nominal thrust (battery sag, T/W 1.6 effective)
seed: 307
leader: {speed_mps: 0.65, start_s_m: 1.0}
follower: {thrust_scale: 0.8}
mission: {observation_s: 10.0, horizon_s: 7.5}
