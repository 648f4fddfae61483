# SPDX-License-Identifier: MIT
# onboard/gatelink: the companion computer's link to the gate MCU (SocketCAN or UDP transport,
# E2E-checked frames via common/, heartbeat, parameters, clock offset, silence) and the
# dock_gate CLI. Linux only.
add_library(airdock_gatelink
  src/transport.cpp src/socketcan.cpp src/udp.cpp src/link.cpp src/node.cpp)
target_include_directories(airdock_gatelink PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(airdock_gatelink PUBLIC airdock_common)
airdock_warnings(airdock_gatelink)
# The flight stack's side of the gate (StackGlue), for dock_onboard and the bench: needs the core.
if(TARGET airdock_core)
  add_library(airdock_gate_glue src/stack_glue.cpp)
  target_link_libraries(airdock_gate_glue PUBLIC airdock_gatelink airdock_core)
  airdock_warnings(airdock_gate_glue)
endif()

find_package(CLI11 CONFIG QUIET)
add_executable(dock_gate tools/dock_gate.cpp)
target_link_libraries(dock_gate PRIVATE airdock_gatelink airdock_program)
if(TARGET CLI11::CLI11)
  target_link_libraries(dock_gate PRIVATE CLI11::CLI11)
endif()
airdock_warnings(dock_gate)

if(AIRDOCK_TESTS)
  airdock_gtest(gatelink_transport_test LABEL onboard SOURCES test/transport_test.cpp
                LIBS airdock_gatelink)
  airdock_gtest(gatelink_link_test LABEL onboard SOURCES test/link_test.cpp LIBS airdock_gatelink)
  # StackGlue against the gate firmware's host build over a link losing 20 % each way.
  if(TARGET airdock_gate_glue AND TARGET airdock_gate_host)
    airdock_gtest(gatelink_glue_test LABEL onboard SOURCES test/stack_glue_test.cpp
                  LIBS airdock_gate_glue airdock_gate_host)
  endif()
  # The link against the gate emulator as its own process: over UDP here (label gate), over
  # SocketCAN vcan0 inside the QEMU VM (gatelink_vm_tests, run by hil_tests/vm, label vm).
  if(TARGET dock_gate_emulator AND NOT CMAKE_CROSSCOMPILING)
    airdock_gtest(gatelink_udp_tests LABEL gate TIMEOUT 60
                  SOURCES test/link_process_test.cpp test/child_process.cpp LIBS airdock_gatelink)
    target_compile_definitions(gatelink_udp_tests PRIVATE GATELINK_TEST_CAN=0
                               GATELINK_EMULATOR="$<TARGET_FILE:dock_gate_emulator>")
    add_dependencies(gatelink_udp_tests dock_gate_emulator)
    add_test(NAME gatelink_dock_gate_cli
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/dock_gate_cli_test.sh $<TARGET_FILE:dock_gate>
                     $<TARGET_FILE:dock_gate_emulator>)
    set_tests_properties(gatelink_dock_gate_cli PROPERTIES LABELS gate TIMEOUT 120)
    add_executable(gatelink_vm_tests test/link_process_test.cpp test/child_process.cpp)
    target_link_libraries(gatelink_vm_tests PRIVATE airdock_gatelink GTest::gtest_main)
    target_compile_definitions(gatelink_vm_tests PRIVATE GATELINK_TEST_CAN=1
                               GATELINK_EMULATOR="/bin/dock_gate_emulator")
    airdock_warnings(gatelink_vm_tests)
  endif()
endif()
