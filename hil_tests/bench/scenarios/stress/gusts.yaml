# SPDX-License-Identifier: MIT
name: stress-gusts
description: 3 m/s mean wind with 4 m/s discrete gusts every ~3 s
seed: 306
leader: {speed_mps: 0.5, start_s_m: 1.0}
wind: {mean_mps: 3.0, from_deg: 90, gust_rate_hz: 0.3, gust_peak_mps: 4.0, gust_duration_s: 2.0}
mission: {observation_s: 10.0, horizon_s: 8.5}
