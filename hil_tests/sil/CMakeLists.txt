# SPDX-License-Identifier: MIT
# hil_tests/sil: software-in-the-loop of the real onboard program (docs/sil.md). dock_bench serve
# (hil_tests/bench/src/serve.cpp) exposes a bench scenario's simulated vehicle over loopback UDP
# as the real peers would (MAVLink 2 like PX4 SITL, UBX, camera frames, the gate firmware on UDP
# CAN) and drives dock_onboard's clock in lock-step; this part holds its test.
foreach(t dock_bench dock_onboard dock_replay)
  if(NOT TARGET ${t})
    message(FATAL_ERROR "sil needs ${t}: AIRDOCK_PARTS must list bench app (and their "
                        "dependencies) or be all")
  endif()
endforeach()

# Sanitizer builds run the quick variant (sil_dock.sh).
set(_sil_mode full)
if(CMAKE_CXX_FLAGS MATCHES "sanitize")
  set(_sil_mode quick)
endif()

if(AIRDOCK_TESTS)
  # dock_onboard, unchanged, in dock_bench serve, lock-step: docks, twice identically, replays.
  add_test(NAME sil_dock_onboard
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/sil_dock.sh $<TARGET_FILE:dock_bench>
                   $<TARGET_FILE:dock_onboard> $<TARGET_FILE:dock_replay>
                   ${CMAKE_CURRENT_SOURCE_DIR}/../bench/scenarios/tests/stationary.yaml
                   ${CMAKE_CURRENT_BINARY_DIR}/sil-test ${_sil_mode})
  # ~16 s in Release (rendering and detecting every frame); ~2 min quick under ASan+UBSan.
  set_tests_properties(sil_dock_onboard PROPERTIES LABELS "bench" TIMEOUT 900 RUN_SERIAL TRUE)
  # The real-time camera thread: frames streamed on CLOCK_MONOTONIC, detected in dock_onboard.
  add_test(NAME sil_camera_realtime
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/sil_realtime.sh $<TARGET_FILE:dock_bench>
                   $<TARGET_FILE:dock_onboard> $<TARGET_FILE:dock_replay>
                   ${CMAKE_CURRENT_SOURCE_DIR}/../bench/scenarios/tests/stationary.yaml
                   ${CMAKE_CURRENT_BINARY_DIR}/sil-realtime)
  set_tests_properties(sil_camera_realtime PROPERTIES LABELS "bench" TIMEOUT 60 RUN_SERIAL TRUE
                       SKIP_RETURN_CODE 77)
  # The same, flying (the operator's start): dock_onboard's camera-to-setpoint latency measured.
  add_test(NAME sil_latency_realtime
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/sil_realtime.sh $<TARGET_FILE:dock_bench>
                   $<TARGET_FILE:dock_onboard> $<TARGET_FILE:dock_replay>
                   ${CMAKE_CURRENT_SOURCE_DIR}/../bench/scenarios/tests/stationary.yaml
                   ${CMAKE_CURRENT_BINARY_DIR}/sil-latency fly 24850)
  set_tests_properties(sil_latency_realtime PROPERTIES LABELS "bench" TIMEOUT 60 RUN_SERIAL TRUE
                       SKIP_RETURN_CODE 77)
  # The autopilot-side failsafe rows (docs/failsafe.md) as SIL tests of dock_onboard against
  # serve's simulated autopilot (autopilot_sim.hpp): judged on the mode requests, the setpoints
  # and the final phase, never on wall-clock time. Each ~2-3 s wall (restart ~13 s: serve notices
  # the killed companion after its 10 s ack timeout).
  set(_port 24900)
  foreach(case link_loss takeover imu_stop preflight_fails restart)
    add_test(NAME sil_failsafe_${case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/sil_failsafe.sh $<TARGET_FILE:dock_bench>
                     $<TARGET_FILE:dock_onboard> ${CMAKE_CURRENT_SOURCE_DIR}/scenarios
                     ${CMAKE_CURRENT_BINARY_DIR}/sil-failsafe-${case} ${case} ${_port})
    set_tests_properties(sil_failsafe_${case} PROPERTIES LABELS "sil" TIMEOUT 180)
    math(EXPR _port "${_port} + 10")
  endforeach()
  # The MCAP of a SIL flight and of a bench trial read by @mcap/core (onboard/app/interop).
  find_program(AIRDOCK_NODE node)
  if(AIRDOCK_NODE)
    set(_mcap ${CMAKE_CURRENT_SOURCE_DIR}/../../onboard/app/interop/mcap_interop.sh)
    set(_stationary ${CMAKE_CURRENT_SOURCE_DIR}/../bench/scenarios/tests/stationary.yaml)
    add_test(NAME sil_interop_mcap
             COMMAND bash ${_mcap} sil $<TARGET_FILE:dock_bench> $<TARGET_FILE:dock_onboard>
                     ${_stationary} ${CMAKE_CURRENT_BINARY_DIR}/sil-mcap)
    set_tests_properties(sil_interop_mcap PROPERTIES LABELS "interop;sil" TIMEOUT 300 RUN_SERIAL TRUE)
    add_test(NAME bench_interop_mcap_trial
             COMMAND bash ${_mcap} bench $<TARGET_FILE:dock_bench> ${_stationary}
                     ${CMAKE_CURRENT_BINARY_DIR}/bench-mcap)
    set_tests_properties(bench_interop_mcap_trial PROPERTIES LABELS "interop" TIMEOUT 120)
  endif()
endif()
