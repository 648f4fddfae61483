# SPDX-License-Identifier: MIT
name: stress-camera-off
description: "no tag measurements at all (camera failed), GNSS only"
seed: 308
leader: {speed_mps: 0.5, start_s_m: 1.0}
camera: {enabled: false}
mission: {observation_s: 10.0, horizon_s: 8.5}
