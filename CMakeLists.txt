# SPDX-License-Identifier: MIT
# airdock: one CMake tree for the gate firmware, the onboard stack, the bench and the protocol.
# The preset picks the target (AIRDOCK_TARGET): host (everything, with tests), gate-mcu (common +
# firmware for the Cortex-M4), onboard-arm64 / onboard-armhf (common + the whole onboard tree and
# its tools for 64- / 32-bit ARM Linux, against a Debian 12 sysroot: toolchains/sysroot.sh).
cmake_minimum_required(VERSION 3.25)
project(airdock VERSION 0.1.0 LANGUAGES C CXX)

set(AIRDOCK_TARGET "host" CACHE STRING "host | gate-mcu | onboard-arm64 | onboard-armhf")
set_property(CACHE AIRDOCK_TARGET PROPERTY STRINGS host gate-mcu onboard-arm64 onboard-armhf)
# AIRDOCK_PARTS limits the build to some parts (a developer working on one part); "all" by default.
set(AIRDOCK_PARTS "all" CACHE STRING "parts to build: all, or a list of common;gate;core;perception;io;gatelink;app;world;camera;bench;vm;fuzz")
option(AIRDOCK_TESTS "build the tests" ON)
option(AIRDOCK_BENCHMARKS "build the Google Benchmarks" ON)
option(AIRDOCK_FUZZ "build the libFuzzer harnesses (needs clang)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(Airdock)
include(AirdockVersion)

if(AIRDOCK_TESTS)
  enable_testing()
  airdock_setup_gtest()
endif()

add_subdirectory(common)
add_subdirectory(firmware_gate)
if(NOT AIRDOCK_TARGET STREQUAL "gate-mcu")
  add_subdirectory(onboard)
endif()
if(AIRDOCK_TARGET STREQUAL "host")
  add_subdirectory(hil_tests)
endif()

# Style is part of the build: every tracked C/C++ file as .clang-format makes it.
find_program(AIRDOCK_CLANG_FORMAT NAMES clang-format clang-format-14)
if(AIRDOCK_TESTS AND AIRDOCK_TARGET STREQUAL "host" AND AIRDOCK_PARTS STREQUAL "all" AND AIRDOCK_CLANG_FORMAT)
  add_test(NAME format_check COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR}
           -DCLANG_FORMAT=${AIRDOCK_CLANG_FORMAT} -P ${CMAKE_SOURCE_DIR}/cmake/FormatCheck.cmake)
  set_tests_properties(format_check PROPERTIES LABELS common)
endif()

# Every program's --help / --version / usage-error exit status alike (program.hpp).
if(AIRDOCK_TESTS AND NOT CMAKE_CROSSCOMPILING)
  set(_airdock_programs)
  foreach(p dock_onboard dock_replay dock_calibrate dock_bench dock_gate dock_gate_emulator)
    if(TARGET ${p})
      list(APPEND _airdock_programs $<TARGET_FILE:${p}>)
    endif()
  endforeach()
  if(_airdock_programs)
    add_test(NAME programs_help_version
             COMMAND bash ${CMAKE_SOURCE_DIR}/onboard/app/test/programs_cli.sh ${_airdock_programs})
    set_tests_properties(programs_help_version PROPERTIES LABELS onboard TIMEOUT 60)
  endif()
  # The vehicle's .deb (./dock package amd64): built, installed by dpkg into a scratch root, the
  # unit verified, its config check run, the packaged dock_onboard flown against dock_bench serve.
  if(TARGET dock_onboard AND TARGET dock_bench AND TARGET dock_gate AND TARGET dock_calibrate)
    add_test(NAME package_deb
             COMMAND bash ${CMAKE_SOURCE_DIR}/packaging/deb/test_package.sh ${CMAKE_BINARY_DIR}
                     $<TARGET_FILE:dock_bench>
                     ${CMAKE_SOURCE_DIR}/hil_tests/bench/scenarios/tests/stationary.yaml
                     ${CMAKE_BINARY_DIR}/package-test)
    set_tests_properties(package_deb PROPERTIES LABELS package TIMEOUT 300 RUN_SERIAL TRUE)
  endif()
endif()

airdock_write_benchmark_list()
