# SPDX-License-Identifier: MIT
# hil_tests/sil: software-in-the-loop of the real onboard program (docs/sil.md). dock_sil runs a
# bench scenario's world in real time and exposes the simulated vehicle over loopback UDP as the
# real peers would (MAVLink 2 like PX4 SITL, UBX, tag corners, the gate firmware on UDP CAN).
foreach(t airdock_bench airdock_app airdock_gate_host airdock_gatelink airdock_camera)
  if(NOT TARGET ${t})
    message(FATAL_ERROR "sil needs ${t}: AIRDOCK_PARTS must list bench app gate gatelink camera "
                        "(and their dependencies) or be all")
  endif()
endforeach()

add_executable(dock_sil src/dock_sil.cpp)
target_link_libraries(dock_sil PRIVATE airdock_bench airdock_app airdock_gate_host airdock_gatelink
  airdock_camera airdock_world airdock_io)
airdock_warnings(dock_sil)

if(AIRDOCK_TESTS)
  # dock_onboard, unchanged, against dock_sil in real time (about 23 s of wall time).
  add_test(NAME sil_dock_onboard
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/sil_dock.sh $<TARGET_FILE:dock_sil>
                   $<TARGET_FILE:dock_onboard> $<TARGET_FILE:dock_replay>
                   ${CMAKE_CURRENT_SOURCE_DIR}/../bench/scenarios/tests/stationary.yaml
                   ${CMAKE_CURRENT_BINARY_DIR}/sil-test)
  set_tests_properties(sil_dock_onboard PROPERTIES LABELS "bench" TIMEOUT 90 RUN_SERIAL TRUE)
endif()
