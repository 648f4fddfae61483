# SPDX-License-Identifier: MIT
# hil_tests/camera: the synthetic camera (library airdock_camera) and the golden-image tests of the
# perception pipeline that need rendered frames (label perception), and its benchmark.
if(NOT TARGET airdock_perception)
  message(FATAL_ERROR "camera needs the perception part: AIRDOCK_PARTS must list perception too")
endif()
find_package(Eigen3 REQUIRED NO_MODULE)

add_library(airdock_camera src/synthetic_camera.cpp src/raycast.cpp src/chessboard.cpp)
target_include_directories(airdock_camera PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(airdock_camera PUBLIC airdock_perception airdock_common Eigen3::Eigen)
airdock_warnings(airdock_camera)

if(AIRDOCK_TESTS)
  airdock_gtest(camera_synthetic_camera_test LABEL perception
    SOURCES tests/synthetic_camera_test.cpp LIBS airdock_camera)
  airdock_gtest(perception_golden_test LABEL perception
    SOURCES tests/golden_detection_test.cpp LIBS airdock_camera)
  airdock_gtest(perception_range_test LABEL perception
    SOURCES tests/range_detection_test.cpp LIBS airdock_camera opencv_imgcodecs)
  airdock_gtest(perception_calibrate_test LABEL perception
    SOURCES tests/calibrate_test.cpp LIBS airdock_camera opencv_imgcodecs)
  target_compile_definitions(perception_calibrate_test PRIVATE
    DOCK_CALIBRATE_PATH="$<TARGET_FILE:dock_calibrate>")
  add_dependencies(perception_calibrate_test dock_calibrate)
  if(TARGET airdock_app)
    # The companion's recording path (FrameTags -> TagGlue's detection sink, what
    # dock_onboard --record-detections writes) into dock_calibrate extrinsics.
    airdock_gtest(perception_extrinsics_record_test LABEL perception
      SOURCES tests/extrinsics_record_test.cpp LIBS airdock_camera airdock_app)
    target_compile_definitions(perception_extrinsics_record_test PRIVATE
      DOCK_CALIBRATE_PATH="$<TARGET_FILE:dock_calibrate>")
    add_dependencies(perception_extrinsics_record_test dock_calibrate)
  endif()
endif()

airdock_benchmark(perception_bench SOURCES bench/perception_bench.cpp LIBS airdock_camera)
