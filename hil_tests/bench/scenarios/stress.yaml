# SPDX-License-Identifier: MIT
campaign: stress
description: conditions where failures are expected; they are counted by cause
trials:
  - stress/gnss_outliers.yaml
  - stress/gnss_dropouts.yaml
  - stress/gnss_latency.yaml
  - stress/can_lossy.yaml
  - stress/can_delay.yaml
  - stress/gusts.yaml
  - stress/thrust_weak.yaml
  - stress/camera_off.yaml
  - stress/fast_short.yaml
  - stress/gate_stuck.yaml
