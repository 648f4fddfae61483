# SPDX-License-Identifier: MIT
campaign: tests
description: the five bench-test scenarios (ctest label bench)
trials: [tests/stationary.yaml, tests/moving_065.yaml, tests/wind5.yaml, tests/miss_goaround.yaml, tests/gate_fault.yaml]
