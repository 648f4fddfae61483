# SPDX-License-Identifier: MIT
campaign: paper
description: >-
  The seed paper's 25 outdoor trials as a simulated campaign: 12 stationary (9 with h = 7 s, 3 with
  h = 5 s, one from the largest separation, wind 0.75-1.8 m/s) and 15 moving (Table 1 speeds
  0.31-0.64 m/s with 10 s observation and 8.5 / 9.5 s horizons, then 7 at 0.65 m/s with h = 7.5 s
  from different starts).
trials:
  - paper/s01.yaml
  - paper/s02.yaml
  - paper/s03.yaml
  - paper/s04.yaml
  - paper/s05.yaml
  - paper/s06.yaml
  - paper/s07.yaml
  - paper/s08.yaml
  - paper/s09.yaml
  - paper/s10.yaml
  - paper/s11.yaml
  - paper/s12.yaml
  - paper/m01.yaml
  - paper/m02.yaml
  - paper/m03.yaml
  - paper/m04.yaml
  - paper/m05.yaml
  - paper/m06.yaml
  - paper/m07.yaml
  - paper/m08.yaml
  - paper/m09.yaml
  - paper/m10.yaml
  - paper/m11.yaml
  - paper/m12.yaml
  - paper/m13.yaml
  - paper/m14.yaml
  - paper/m15.yaml
