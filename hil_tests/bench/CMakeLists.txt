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

add_library(airdock_bench
  src/scenario.cpp
  src/campaign.cpp
  src/can_port.cpp
  src/gate_loop.cpp
  src/trial.cpp
  src/setup.cpp
  src/report.cpp
  src/trial_mcap.cpp)
target_include_directories(airdock_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(airdock_bench PUBLIC airdock_world airdock_core airdock_camera
  airdock_perception airdock_gate_host airdock_gate_glue airdock_io yaml-cpp Threads::Threads)
airdock_warnings(airdock_bench)

add_executable(dock_bench src/main.cpp)
target_link_libraries(dock_bench PRIVATE airdock_bench CLI11::CLI11)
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
    SOURCES test/scenario_test.cpp test/can_port_test.cpp test/report_test.cpp
            test/trial_mcap_test.cpp
    LIBS airdock_bench)
  target_compile_definitions(bench_unit_test PRIVATE
    AIRDOCK_BENCH_SCENARIOS="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
  airdock_gtest(bench_mission_test LABEL bench TIMEOUT 600
    SOURCES test/mission_test.cpp LIBS airdock_bench)
  target_compile_definitions(bench_mission_test PRIVATE
    AIRDOCK_BENCH_SCENARIOS="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
  # The paper's campaign, geometric camera, both estimators: long (ASan skips bench-long).
  add_test(NAME bench_campaign_paper
    COMMAND dock_bench campaign paper --jobs 2 --no-logs --no-plots
            --out ${CMAKE_CURRENT_BINARY_DIR}/campaign_paper)
  set_tests_properties(bench_campaign_paper PROPERTIES LABELS "bench;bench-long" TIMEOUT 1800
    PASS_REGULAR_EXPRESSION "docked [0-9]+/[0-9]+")
endif()
