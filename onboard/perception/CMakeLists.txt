# SPDX-License-Identifier: MIT
# onboard/perception: AprilTag detection, IPPE-square pose, calibration (library
# airdock_perception), the dock_calibrate tool, tests (label perception) and benchmarks.
# OpenCV through cmake/AirdockOpenCV.cmake (Debian's component -dev packages have no CMake config):
# core, imgproc, calib3d only; calibration images are read by onboard/io's airdock_io_image (no
# imgcodecs, which brings GDAL onto the vehicle). Cross builds find them in the Debian sysroot.
include(AirdockOpenCV)
airdock_opencv(_cv_found COMPONENTS core imgproc calib3d)
find_package(apriltag QUIET)
find_package(Eigen3 REQUIRED NO_MODULE)
if(NOT apriltag_FOUND OR NOT _cv_found)
  message(FATAL_ERROR "perception needs Debian's libapriltag-dev and libopencv-{core,imgproc,calib3d}-dev")
endif()
if(NOT TARGET airdock_perception_opencv)
  add_library(airdock_perception_opencv INTERFACE)
  target_link_libraries(airdock_perception_opencv INTERFACE airdock::opencv_core
    airdock::opencv_imgproc airdock::opencv_calib3d)
endif()

add_library(airdock_perception
  src/calibration.cpp
  src/tag_family.cpp
  src/tag_pose.cpp
  src/tag_detector.cpp
  src/calibrate.cpp
  src/pose_history.cpp
  src/tag_fix.cpp)
target_include_directories(airdock_perception PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# image_u8_destroy (for apriltag_to_image's bitmap) lives in libapriltag-utils.
target_link_libraries(airdock_perception
  PUBLIC airdock_common Eigen3::Eigen airdock_perception_opencv
  PRIVATE apriltag::apriltag apriltag::apriltag-utils airdock_io_image)
airdock_warnings(airdock_perception)

add_executable(dock_calibrate tools/dock_calibrate.cpp)
target_link_libraries(dock_calibrate PRIVATE airdock_perception airdock_program)
airdock_warnings(dock_calibrate)

if(AIRDOCK_TESTS)
  airdock_gtest(perception_calibration_test LABEL perception
    SOURCES tests/calibration_test.cpp LIBS airdock_perception)
  airdock_gtest(perception_tag_pose_test LABEL perception
    SOURCES tests/tag_pose_test.cpp LIBS airdock_perception)
  airdock_gtest(perception_pose_history_test LABEL perception
    SOURCES tests/pose_history_test.cpp LIBS airdock_perception)
  airdock_gtest(perception_tag_fix_test LABEL perception
    SOURCES tests/tag_fix_test.cpp LIBS airdock_perception)
  airdock_gtest(perception_tag_detector_test LABEL perception
    SOURCES tests/tag_detector_test.cpp LIBS airdock_perception)
endif()
