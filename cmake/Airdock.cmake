# SPDX-License-Identifier: MIT
# Project-wide CMake helpers: warnings, part selection, tests with labels, benchmarks.
include_guard(GLOBAL)

# airdock_want(<part> <outvar>): TRUE when AIRDOCK_PARTS is "all" or lists <part>.
function(airdock_want part outvar)
  if(AIRDOCK_PARTS STREQUAL "all" OR part IN_LIST AIRDOCK_PARTS)
    set(${outvar} TRUE PARENT_SCOPE)
  else()
    set(${outvar} FALSE PARENT_SCOPE)
  endif()
endfunction()

# Warnings are errors on our code (never on Debian's headers, which come in as SYSTEM).
set(AIRDOCK_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Woverloaded-virtual
    -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough -Werror)
function(airdock_warnings target)
  target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${AIRDOCK_WARNINGS}>
                                           $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Werror>)
endfunction()

# Strict flags for code that also builds for the MCU (common/, firmware_gate/ logic).
function(airdock_embedded_flags target)
  airdock_warnings(${target})
  target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wconversion -Wsign-conversion
                         -fno-exceptions -fno-rtti>)
endfunction()

# GoogleTest: Debian's prebuilt libraries on the host; built from /usr/src/googletest when cross
# compiling (libgtest-dev's libraries are for the host architecture only).
macro(airdock_setup_gtest)
  if(AIRDOCK_TARGET STREQUAL "gate-mcu")
    # The MCU runs its tests as a semihosting image, not with GoogleTest.
  elseif(CMAKE_CROSSCOMPILING)
    if(NOT TARGET gtest)
      set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
      set(BUILD_GMOCK ON CACHE BOOL "" FORCE)
      add_subdirectory(/usr/src/googletest ${CMAKE_BINARY_DIR}/_googletest EXCLUDE_FROM_ALL)
      # googletest >= 1.11 defines the GTest:: aliases itself.
      if(NOT TARGET GTest::gtest)
        add_library(GTest::gtest ALIAS gtest)
        add_library(GTest::gtest_main ALIAS gtest_main)
        add_library(GTest::gmock ALIAS gmock)
      endif()
    endif()
  else()
    find_package(GTest REQUIRED)
  endif()
  include(GoogleTest)
endmacro()

# airdock_gtest(<name> LABEL <label> SOURCES ... LIBS ... [TIMEOUT s])
# One test executable; on the host each TEST() becomes a ctest case (discovered when ctest runs),
# when cross compiling the whole binary is one case run under CMAKE_CROSSCOMPILING_EMULATOR.
function(airdock_gtest name)
  cmake_parse_arguments(A "" "LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  set(parts common gate gate-qemu onboard perception bench vm interop fuzz arm64 armhf hil)
  if(NOT A_LABEL IN_LIST parts)
    message(FATAL_ERROR "airdock_gtest(${name}): LABEL must name its part, one of: ${parts}")
  endif()
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_LIBS} GTest::gtest_main GTest::gmock)
  airdock_warnings(${name})
  set(labels ${A_LABEL})
  if(CMAKE_CROSSCOMPILING AND AIRDOCK_TARGET MATCHES "^onboard-(arm64|armhf)$")
    list(APPEND labels ${CMAKE_MATCH_1})
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS "${labels}" TIMEOUT ${A_TIMEOUT})
  else()
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS "${labels}" TIMEOUT ${A_TIMEOUT})
  endif()
endfunction()

# airdock_benchmark(<name> SOURCES ... LIBS ...): a Google Benchmark program; `./dock bench` runs
# every target listed in the AIRDOCK_BENCHMARK_TARGETS global property.
function(airdock_benchmark name)
  if(NOT AIRDOCK_BENCHMARKS OR CMAKE_CROSSCOMPILING)
    return()
  endif()
  cmake_parse_arguments(A "" "" "SOURCES;LIBS" ${ARGN})
  find_package(benchmark REQUIRED)
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_LIBS} benchmark::benchmark)
  airdock_warnings(${name})
  set_property(GLOBAL APPEND PROPERTY AIRDOCK_BENCHMARK_TARGETS ${name})
endfunction()

# Writes build/<preset>/benchmarks.txt, one benchmark binary a line (read by `./dock bench`).
function(airdock_write_benchmark_list)
  get_property(benches GLOBAL PROPERTY AIRDOCK_BENCHMARK_TARGETS)
  set(lines "")
  foreach(b IN LISTS benches)
    string(APPEND lines "$<TARGET_FILE:${b}>\n")
  endforeach()
  file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/benchmarks.txt CONTENT "${lines}")
endfunction()
