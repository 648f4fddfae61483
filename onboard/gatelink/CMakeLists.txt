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

find_package(CLI11 CONFIG QUIET)
add_executable(dock_gate tools/dock_gate.cpp)
target_link_libraries(dock_gate PRIVATE airdock_gatelink)
if(TARGET CLI11::CLI11)
  target_link_libraries(dock_gate PRIVATE CLI11::CLI11)
endif()
airdock_warnings(dock_gate)

if(AIRDOCK_TESTS)
  airdock_gtest(gatelink_transport_test LABEL gatelink SOURCES test/transport_test.cpp
                LIBS airdock_gatelink)
  airdock_gtest(gatelink_link_test LABEL gatelink SOURCES test/link_test.cpp LIBS airdock_gatelink)
endif()
