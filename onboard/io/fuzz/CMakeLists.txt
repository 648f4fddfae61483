# SPDX-License-Identifier: MIT
# libFuzzer harnesses (AIRDOCK_FUZZ=ON, clang). Each is a ctest (label `fuzz`) that runs for a
# bounded time from the seed corpus in the tree; new inputs go to the build tree, never the source.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "AIRDOCK_FUZZ needs clang (use the fuzz preset: clang++-14)")
endif()
set(AIRDOCK_FUZZ_SECONDS 20 CACHE STRING "run time of each fuzz test in ctest")
set(AIRDOCK_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)

function(airdock_fuzzer name corpus)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE airdock_io)
  target_compile_options(${name} PRIVATE ${AIRDOCK_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${AIRDOCK_FUZZ_FLAGS})
  airdock_warnings(${name})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/${name}-corpus)
  file(MAKE_DIRECTORY ${work})
  add_test(NAME ${name}
           COMMAND ${name} -max_total_time=${AIRDOCK_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=1024
                   -print_final_stats=1 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${name}-
                   ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
  set_tests_properties(${name} PROPERTIES LABELS "fuzz" TIMEOUT 120)
endfunction()

airdock_fuzzer(fuzz_mavlink mavlink fuzz_mavlink.cpp)
airdock_fuzzer(fuzz_ubx ubx fuzz_ubx.cpp)
airdock_fuzzer(fuzz_frames frames fuzz_frames.cpp)

# The config loader lives in onboard/app, which the fuzz preset does not build: compile its one
# source here (it needs only yaml-cpp and the header-only parts of the core's config structs).
find_package(yaml-cpp QUIET)
find_package(Eigen3 3.3 QUIET NO_MODULE)
set(_app ${CMAKE_CURRENT_SOURCE_DIR}/../../app)
if(yaml-cpp_FOUND AND Eigen3_FOUND AND EXISTS ${_app}/src/config.cpp)
  airdock_fuzzer(fuzz_config config fuzz_config.cpp ${_app}/src/config.cpp)
  target_include_directories(fuzz_config PRIVATE ${_app}/include
                             ${CMAKE_CURRENT_SOURCE_DIR}/../../core/include)
  target_link_libraries(fuzz_config PRIVATE yaml-cpp Eigen3::Eigen)
else()
  message(STATUS "fuzz_config not built (needs yaml-cpp, Eigen and onboard/app)")
endif()
