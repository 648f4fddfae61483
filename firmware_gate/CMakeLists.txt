# SPDX-License-Identifier: MIT
# Gate firmware (docs/gate.md). Libraries:
#   airdock_gate_logic   the pure gate logic (+ node glue to common/'s protocol); host and MCU
#   airdock_gate_drivers header-only STM32F405 register drivers, templated on a register bus
#   airdock_gate_host    the host HAL (simulated clock, load cell, servo model, CAN port) and
#                        GateHost, the documented way to run the gate on a PC (host only)
# On AIRDOCK_TARGET=gate-mcu: the flight, bench and QEMU test images (stm32f405/, qemu/).
airdock_want(gate want)
if(NOT want)
  return()
endif()

add_library(airdock_gate_logic STATIC logic/src/force_filter.cpp logic/src/logic.cpp
                                      logic/src/node.cpp)
target_include_directories(airdock_gate_logic PUBLIC logic/include hal/include)
target_link_libraries(airdock_gate_logic PUBLIC airdock_common)
airdock_embedded_flags(airdock_gate_logic)

# STM32F405 register-level drivers (RM0090), header-only templates over a register bus.
add_library(airdock_gate_drivers STATIC stm32f405/src/drivers.cpp)
target_include_directories(airdock_gate_drivers PUBLIC stm32f405/include)
target_link_libraries(airdock_gate_drivers PUBLIC airdock_common)
airdock_embedded_flags(airdock_gate_drivers)

# The logic test vectors: one table, run by gtest on the host and by the QEMU image on the M4.
add_library(airdock_gate_vectors STATIC tests/vectors/logic_vectors.cpp)
target_include_directories(airdock_gate_vectors PUBLIC tests)
target_link_libraries(airdock_gate_vectors PUBLIC airdock_gate_logic)
airdock_embedded_flags(airdock_gate_vectors)

if(AIRDOCK_TARGET STREQUAL "gate-mcu")
    # Per-function stack frames and call graphs for the image check (gate_image.txt): the
  # worst-case stack depth of the flight image is computed from these (stm32f405/stack_depth.py).
  # common/ is included (flags only add .su/.ci outputs; its code is unchanged).
  foreach(t airdock_gate_logic airdock_gate_drivers airdock_common)
    target_compile_options(${t} PRIVATE -fstack-usage -fcallgraph-info=su)
  endforeach()
  include(cmake/GateImage.cmake)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/stm32f405/CMakeLists.txt)
    add_subdirectory(stm32f405)
  endif()
  add_subdirectory(qemu)
  return()
endif()

# Host HAL + GateHost: the gate on a PC (tests, bench, firmware_gate/emulator/).
add_library(airdock_gate_host STATIC host/src/host_hal.cpp host/src/gate_host.cpp)
target_include_directories(airdock_gate_host PUBLIC host/include)
target_link_libraries(airdock_gate_host PUBLIC airdock_gate_logic)
airdock_warnings(airdock_gate_host)

if(AIRDOCK_TESTS)
  airdock_gtest(gate_logic_test LABEL gate SOURCES tests/logic_test.cpp LIBS airdock_gate_vectors)
  airdock_gtest(gate_force_filter_test LABEL gate SOURCES tests/force_filter_test.cpp
                LIBS airdock_gate_logic)
  airdock_gtest(gate_drivers_test LABEL gate SOURCES tests/drivers_test.cpp
                LIBS airdock_gate_drivers)
  target_include_directories(gate_drivers_test PRIVATE tests)
  airdock_gtest(gate_node_test LABEL gate SOURCES tests/node_test.cpp
                LIBS airdock_gate_host airdock_common_golden)
  airdock_gtest(gate_latency_test LABEL gate SOURCES tests/latency_test.cpp LIBS airdock_gate_host)
  # Needs a physical board (ST-Link + USB-CAN); skips with the reason otherwise.
  airdock_gtest(gate_hil_test LABEL hil SOURCES tests/hil_test.cpp LIBS airdock_common)
endif()

if(AIRDOCK_TARGET STREQUAL "host" AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/emulator/CMakeLists.txt)
  add_subdirectory(emulator)
endif()
