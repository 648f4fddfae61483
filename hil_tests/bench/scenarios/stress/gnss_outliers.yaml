# SPDX-License-Identifier: MIT
name: stress-gnss-outliers
description: one RTK fix in ten is an outlier of 0.3-1 m (both receivers)
seed: 301
leader: {speed_mps: 0.5, start_s_m: 1.0}
gnss: {outlier_prob: 0.1}
mission: {observation_s: 10.0, horizon_s: 8.5}
