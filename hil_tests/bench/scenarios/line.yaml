# SPDX-License-Identifier: MIT
campaign: line
description: >-
  The paper's moving trial m08 on a line that is not the benign default (the opt-in line
  features of issue #13): string waves of 5 cm (first three modes), the A-frame yawing +-5 deg
  over 3 s, and a slack, low-tension line (35 N/m: 4T/L with T ~150 N), each on and off.
base: paper/m08.yaml
grid:
  leader.wave_amp_m: [0.0, 0.05]
  leader.yaw_amp_deg: [0.0, 5.0]
  leader.line_stiffness_npm: [350, 35]
repeat: 2
