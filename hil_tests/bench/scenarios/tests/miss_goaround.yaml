# SPDX-License-Identifier: MIT
name: test-miss-goaround
description: >-
  bench test - the operator starts the trolley (0.8 m/s) 1.5 s before the planned contact
  (T_f = 12.0 s) and a 6 m/s gust across the bar hits 0.6 s before it, too late for any replan:
  the bar has moved off the gate's 0.4 m, the follower misses, flies the go-around and holds a
  hover clear of the platform (one attempt only). (The gust alone no longer makes a miss since
  the gate's terminal-rise contact path: the follower docks through it.)
seed: 14
duration_s: 30
expect: missed_hover
leader: {speed_mps: 0.0, start_s_m: 8.5, speed2_mps: 0.8, speed2_time_s: 10.5}
follower:
  start: {along_m: 0.0, across_m: 4.0, below_m: 1.0}
wind: {mean_mps: 0.5, from_deg: 0, gust_at_s: 11.4, gust_peak_mps: 6.0, gust_duration_s: 1.2,
       gust_from_deg: 90}
mission: {observation_s: 4.0, horizon_s: 7.0, handover_s: 1.0, max_attempts: 1}
