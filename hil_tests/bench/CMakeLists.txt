# SPDX-License-Identifier: MIT
# hil_tests/bench: scenarios, campaigns, the dock_bench runner, the bench tests (docs/bench.md).
# Needs the world, the onboard core, perception + camera, the gate firmware (host) and gatelink.
foreach(t airdock_world airdock_core airdock_perception airdock_camera airdock_gate_host
          airdock_gatelink airdock_gate_glue airdock_io)
  if(NOT TARGET ${t})
    message(FATAL_ERROR "bench needs ${t}: AIRDOCK_PARTS must list world core perception camera io "
                        "gate gatelink (or be all)")
  endif()
endforeach()
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# The realistic camera's MJPG round trip (realism.hpp) encodes and decodes with OpenCV imgcodecs:
# the bench's, never the vehicle's (dock_onboard decodes MJPG with libjpeg-turbo).
include(AirdockOpenCV)
airdock_opencv(_bench_cv COMPONENTS imgcodecs)
if(NOT _bench_cv)
  message(FATAL_ERROR "bench needs OpenCV imgcodecs (Debian: libopencv-imgcodecs-dev)")
endif()

add_library(airdock_bench
  src/scenario.cpp
  src/campaign.cpp
  src/can_port.cpp
  src/gate_loop.cpp
  src/judge.cpp
  src/trial.cpp
  src/setup.cpp
  src/report.cpp
  src/faults.cpp
  src/autopilot_sim.cpp
  src/fault_injection.cpp
  src/realism.cpp
  src/config_error.cpp
  src/shard.cpp
  src/trial_mcap.cpp)
target_include_directories(airdock_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(airdock_bench PUBLIC airdock_world airdock_core airdock_camera
  airdock_perception airdock_gate_host airdock_gate_glue airdock_io yaml-cpp Threads::Threads
  airdock::opencv_imgcodecs)
airdock_warnings(airdock_bench)

add_executable(dock_bench src/main.cpp)
target_link_libraries(dock_bench PRIVATE airdock_bench CLI11::CLI11 airdock_program)
target_compile_definitions(dock_bench PRIVATE
  AIRDOCK_BENCH_SCENARIOS="${CMAKE_CURRENT_SOURCE_DIR}/scenarios"
  AIRDOCK_BENCH_PLOT="${CMAKE_CURRENT_SOURCE_DIR}/plot.py")
airdock_warnings(dock_bench)
if(TARGET airdock_app AND TARGET airdock_io)
  # dock_bench serve: the SIL server for dock_onboard (docs/sil.md); needs the onboard app's
  # lock-step protocol and tag datagrams and the MAVLink/UBX adapters.
  target_sources(dock_bench PRIVATE src/serve.cpp)
  target_link_libraries(dock_bench PRIVATE airdock_app airdock_io)
  target_compile_definitions(dock_bench PRIVATE AIRDOCK_BENCH_SERVE=1)
endif()

if(AIRDOCK_TESTS)
  airdock_gtest(bench_unit_test LABEL bench
    SOURCES test/scenario_test.cpp test/can_port_test.cpp test/report_test.cpp test/judge_test.cpp
            test/faults_test.cpp test/autopilot_sim_test.cpp test/realism_test.cpp
            test/config_error_test.cpp
            test/shard_test.cpp test/trial_mcap_test.cpp
    LIBS airdock_bench)
  target_compile_definitions(bench_unit_test PRIVATE
    AIRDOCK_BENCH_SCENARIOS="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
  airdock_gtest(bench_mission_test LABEL bench TIMEOUT 600
    SOURCES test/mission_test.cpp LIBS airdock_bench)
  target_compile_definitions(bench_mission_test PRIVATE
    AIRDOCK_BENCH_SCENARIOS="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
  # Command-line usage errors and bad input exit 2 (docs/bench.md), not CLI11's own codes.
  set(_bad ${CMAKE_CURRENT_BINARY_DIR}/bad_input)
  foreach(case
      "negative_trials|campaign tests --trials -3|--trials"
      "negative_seed|campaign tests --seed -1|--seed"
      "unknown_option|campaign tests --trails 3|--trails"
      "bad_sensors|run x.yaml --sensors perfect|--sensors"
      "missing_file|run /nonexistent/s.yaml|/nonexistent/s.yaml")
    string(REPLACE "|" ";" _c "${case}")
    list(GET _c 0 _name)
    list(GET _c 1 _args)
    list(GET _c 2 _expect)
    add_test(NAME bench_cli_exit2_${_name}
      COMMAND sh -c "$<TARGET_FILE:dock_bench> ${_args} --out ${_bad} >/dev/null 2>${_bad}_${_name}.err; rc=$?; cat ${_bad}_${_name}.err; test $rc -eq 2 && grep -q -- '${_expect}' ${_bad}_${_name}.err")
    set_tests_properties(bench_cli_exit2_${_name} PROPERTIES LABELS bench TIMEOUT 60)
  endforeach()
  # A small field campaign (realistic sensors + configuration errors, seed 1766390400). Floors
  # from what the merged tree measures (docs/results.md): 11/30 docked, 7 unsafe (gate closed on
  # nothing x4, prop strike x3); the floor sits 3 below / 3 above, so a change that loses docks or
  # adds unsafe endings fails it. Low on purpose: these are the figures, not a target.
  add_test(NAME bench_campaign_field_small
    COMMAND dock_bench campaign field --trials 30 --seed 1766390400 --jobs 2 --no-logs --no-plots
            --min-docked 8 --max-unsafe 10
            --out ${CMAKE_CURRENT_BINARY_DIR}/campaign_field_small)
  set_tests_properties(bench_campaign_field_small PROPERTIES LABELS "bench;bench-long" TIMEOUT 1800
    PASS_REGULAR_EXPRESSION "docked [0-9]+/30" FAIL_REGULAR_EXPRESSION "FLOOR:")
  # A slice of the fault campaign (issue 14): its first 40 trials, spread over the 4 conditions,
  # the 5 phase triggers and most fault kinds (faults.yaml; development seed 101). Floors from what
  # this tree measures (docs/results.md, "The fault campaign"): 20/40 docked, 3 unsafe; the floor
  # sits 3 below / 2 above, so a change that adds unsafe endings under faults fails it. ~10-20 s.
  add_test(NAME bench_campaign_faults_slice
    COMMAND dock_bench campaign faults --trials 40 --seed 101 --jobs 2 --no-logs --no-plots
            --min-docked 17 --max-unsafe 5
            --out ${CMAKE_CURRENT_BINARY_DIR}/campaign_faults_slice)
  set_tests_properties(bench_campaign_faults_slice PROPERTIES LABELS "bench;bench-long"
    TIMEOUT 1200 PASS_REGULAR_EXPRESSION "docked [0-9]+/40" FAIL_REGULAR_EXPRESSION "FLOOR:")
  # The paper's campaign, geometric camera, our estimator: long (ASan skips bench-long). Floors
  # (docs/results/bench.md, "Floors"): measured under the judge 23/27 docked and 4 unsafe
  # (nominal configuration, in-sample); the floor sits 3 below the docked count and 2 above the
  # unsafe count, so a change that loses docks or adds unsafe endings fails it. Since the
  # closed-empty go-around (docs/failsafe.md): 27/27, 0 unsafe; the floors are the integrator's.
  add_test(NAME bench_campaign_paper
    COMMAND dock_bench campaign paper --jobs 2 --no-logs --no-plots --min-docked 20
            --max-unsafe 6 --out ${CMAKE_CURRENT_BINARY_DIR}/campaign_paper)
  set_tests_properties(bench_campaign_paper PROPERTIES LABELS "bench;bench-long" TIMEOUT 1800
    PASS_REGULAR_EXPRESSION "docked [0-9]+/[0-9]+" FAIL_REGULAR_EXPRESSION "FLOOR:")
endif()

if(AIRDOCK_TESTS)
  # Campaigns beyond one machine (docs/scale.md): shards merged == the unsharded run, byte for
  # byte (the paper with trial logs and plots; 500 Monte Carlo trials), resumable; the shards as a
  # Slurm job array on a single-node Slurm started by the test, and through GNU parallel (local
  # and over ssh to an sshd of the test's own on 127.0.0.1). Exit 77 = skipped, with the reason.
  set(scale_dir ${CMAKE_CURRENT_SOURCE_DIR}/scale)
  add_test(NAME bench_scale_identity_paper
    COMMAND ${scale_dir}/shard_identity_test.sh $<TARGET_FILE:dock_bench> paper 4)
  add_test(NAME bench_scale_identity_montecarlo
    COMMAND ${scale_dir}/shard_identity_test.sh $<TARGET_FILE:dock_bench> montecarlo 5
            --trials 500 --no-logs)
  add_test(NAME bench_scale_parallel
    COMMAND ${scale_dir}/parallel_test.sh $<TARGET_FILE:dock_bench> paper 3 --no-logs)
  add_test(NAME bench_scale_slurm
    COMMAND ${scale_dir}/slurm_test.sh $<TARGET_FILE:dock_bench> paper 3 --no-logs)
  set_tests_properties(bench_scale_identity_paper bench_scale_identity_montecarlo
    bench_scale_parallel bench_scale_slurm PROPERTIES
    LABELS "bench;bench-long;scale" TIMEOUT 1800 SKIP_RETURN_CODE 77)
endif()
