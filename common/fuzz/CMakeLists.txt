# SPDX-License-Identifier: MIT
# common/fuzz: libFuzzer harnesses for gatecan's frame decoder and Receiver state machine
# (clang with -fsanitize=fuzzer,address,undefined; the `fuzz` preset). common's sources are
# compiled again here with the same instrumentation, so coverage guides the fuzzer into them.
# Each harness is a ctest (label `fuzz`) that runs for AIRDOCK_FUZZ_SECONDS from the corpus in
# the tree (corpus/<name>, read only) plus a working corpus in the build tree.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "common/fuzz needs clang (libFuzzer): use the fuzz preset")
endif()
set(AIRDOCK_FUZZ_SECONDS 20 CACHE STRING "seconds each fuzz ctest runs")
set(fuzz_flags -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)

file(GLOB common_srcs ${CMAKE_CURRENT_SOURCE_DIR}/../src/*.cpp)
add_library(gatecan_fuzz_common STATIC ${common_srcs})
target_include_directories(gatecan_fuzz_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_compile_options(gatecan_fuzz_common PRIVATE -fsanitize=fuzzer-no-link ${fuzz_flags})
airdock_embedded_flags(gatecan_fuzz_common)

foreach(h frame_decoder receiver)
  add_executable(fuzz_${h} fuzz_${h}.cpp)
  target_link_libraries(fuzz_${h} PRIVATE gatecan_fuzz_common)
  target_compile_options(fuzz_${h} PRIVATE -fsanitize=fuzzer ${fuzz_flags})
  target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer ${fuzz_flags})
  airdock_warnings(fuzz_${h})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus_${h})
  add_test(NAME fuzz_${h}
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
                   UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
                   $<TARGET_FILE:fuzz_${h}> -max_total_time=${AIRDOCK_FUZZ_SECONDS} -seed=1
                   -rss_limit_mb=1024 -print_final_stats=1 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/
                   ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${h})
  set_tests_properties(fuzz_${h} PROPERTIES LABELS fuzz TIMEOUT 120)
  file(MAKE_DIRECTORY ${work})
endforeach()

# Writes the seed corpora (valid frames of every message, and sequences of them) into the source
# tree: `cmake --build <dir> --target gatecan_fuzz_seeds_update` after a protocol change.
add_executable(gatecan_fuzz_seeds fuzz_seeds.cpp)
target_link_libraries(gatecan_fuzz_seeds PRIVATE gatecan_fuzz_common)
target_compile_options(gatecan_fuzz_seeds PRIVATE ${fuzz_flags})
target_link_options(gatecan_fuzz_seeds PRIVATE ${fuzz_flags})
airdock_warnings(gatecan_fuzz_seeds)
add_custom_target(gatecan_fuzz_seeds_update
                  COMMAND gatecan_fuzz_seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus
                  COMMENT "writing common/fuzz/corpus seeds")
