# SPDX-License-Identifier: MIT
# onboard/app: dock_onboard (the program on the companion) and dock_replay, on top of
# airdock_core (the flight core) and airdock_io (the adapters). Library airdock_app holds the
# config loader, the raw log and the deterministic OnboardCore, so tests and both programs share it.
# yaml-cpp: in a cross build from the target's sysroot (toolchains/sysroot.sh), never the host's.
find_package(yaml-cpp REQUIRED)
# The gate link and the tag pose come from their parts.
foreach(t airdock_core airdock_io airdock_gatelink airdock_perception)
  if(NOT TARGET ${t})
    message(FATAL_ERROR "app needs ${t}: AIRDOCK_PARTS must list core io gatelink perception "
                        "(or be all)")
  endif()
endforeach()

add_library(airdock_app src/config.cpp src/config_load.cpp src/raw_log.cpp src/onboard_core.cpp src/gate_glue.cpp
  src/flight_mcap.cpp
  src/tag_glue.cpp src/frame_tags.cpp src/bench_csv.cpp src/loop_clock.cpp)
target_include_directories(airdock_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(airdock_app PUBLIC airdock_core airdock_io airdock_gate_glue airdock_perception
  PRIVATE yaml-cpp)
airdock_warnings(airdock_app)

add_executable(dock_onboard tools/dock_onboard.cpp)
target_link_libraries(dock_onboard PRIVATE airdock_app airdock_program)
if(TARGET airdock_io_camera)
  # V4L2 frames (grey, no OpenCV videoio / imgcodecs) through the AprilTag detector
  # (camera.source v4l2).
  target_link_libraries(dock_onboard PRIVATE airdock_io_camera)
  target_compile_definitions(dock_onboard PRIVATE AIRDOCK_APP_V4L2=1)
endif()
airdock_warnings(dock_onboard)
add_executable(dock_replay tools/dock_replay.cpp)
target_link_libraries(dock_replay PRIVATE airdock_app airdock_program)
airdock_warnings(dock_replay)
add_executable(fake_autopilot tools/fake_autopilot.cpp)
target_link_libraries(fake_autopilot PRIVATE airdock_io)
airdock_warnings(fake_autopilot)

if(AIRDOCK_TESTS)
  airdock_gtest(app_config_test LABEL onboard SOURCES test/config_test.cpp LIBS airdock_app)
  airdock_gtest(app_raw_log_test LABEL onboard SOURCES test/raw_log_test.cpp LIBS airdock_app)
  airdock_gtest(app_onboard_core_test LABEL onboard SOURCES test/onboard_core_test.cpp LIBS airdock_app)
  airdock_gtest(app_tag_glue_test LABEL onboard SOURCES test/tag_glue_test.cpp LIBS airdock_app)
  airdock_gtest(app_frame_tags_test LABEL onboard SOURCES test/frame_tags_test.cpp
                LIBS airdock_app airdock::opencv_imgproc)
  airdock_gtest(app_loop_clock_test LABEL onboard SOURCES test/loop_clock_test.cpp LIBS airdock_app)
  airdock_gtest(app_flight_mcap_test LABEL onboard SOURCES test/flight_mcap_test.cpp LIBS airdock_app)
  if(TARGET airdock_gate_host)
    # Against the gate firmware's own logic (needs the gate part).
    airdock_gtest(app_gate_glue_test LABEL onboard SOURCES test/gate_glue_test.cpp
                  LIBS airdock_app airdock_gate_host)
  endif()
  if(NOT CMAKE_CROSSCOMPILING)
    # The real programs: exit codes for a bad config, a missing device, no autopilot; then a run
    # against fake_autopilot over UDP whose log dock_replay reproduces bit for bit.
    add_test(NAME app_dock_onboard_cli
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/dock_onboard_cli.sh
                     $<TARGET_FILE:dock_onboard> $<TARGET_FILE:dock_replay>
                     $<TARGET_FILE:fake_autopilot> ${CMAKE_CURRENT_BINARY_DIR}/cli-test)
    set_tests_properties(app_dock_onboard_cli PROPERTIES LABELS "onboard" TIMEOUT 60)
    # docs/config.md is generated from the parser's key table (config_keys()).
    add_test(NAME app_config_reference_matches
             COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:dock_onboard> -DARGS=--config-reference
                     -DEXPECTED=${PROJECT_SOURCE_DIR}/docs/config.md
                     "-DREGENERATE=build/host/onboard/app/dock_onboard --config-reference > docs/config.md"
                     -P ${PROJECT_SOURCE_DIR}/cmake/CompareOutput.cmake)
    set_tests_properties(app_config_reference_matches PROPERTIES LABELS "onboard")
    add_subdirectory(interop)
  endif()
endif()
