# SPDX-License-Identifier: MIT
# firmware_gate/emulator: dock_gate_emulator, the gate as a standalone process (host only). It
# wraps the firmware's GateHost (airdock_gate_host: GateNode + logic on the host HAL) and puts it
# on gatelink's SocketCAN or UDP transport (so it needs the gatelink part too).
airdock_want(gatelink want_gatelink)
if(NOT want_gatelink)
  message(STATUS "emulator: the gatelink part is not built; dock_gate_emulator skipped")
  return()
endif()
find_package(CLI11 CONFIG QUIET)

add_library(airdock_gate_emulator STATIC src/emulator.cpp src/force_script.cpp)
target_include_directories(airdock_gate_emulator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(airdock_gate_emulator PUBLIC airdock_gate_host airdock_common)
airdock_warnings(airdock_gate_emulator)

add_executable(dock_gate_emulator src/main.cpp)
target_link_libraries(dock_gate_emulator PRIVATE airdock_gate_emulator airdock_gatelink airdock_program)
if(TARGET CLI11::CLI11)
  target_link_libraries(dock_gate_emulator PRIVATE CLI11::CLI11)
endif()
airdock_warnings(dock_gate_emulator)

if(AIRDOCK_TESTS)
  airdock_gtest(gate_emulator_test LABEL gate SOURCES test/emulator_test.cpp
                LIBS airdock_gate_emulator)
endif()
if(AIRDOCK_TESTS)
  add_test(NAME gate_emulator_cli
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/emulator_cli_test.sh $<TARGET_FILE:dock_gate_emulator>)
  set_tests_properties(gate_emulator_cli PROPERTIES LABELS gate TIMEOUT 30)
endif()
