# SPDX-License-Identifier: MIT
# onboard/io: the adapters at the edges of the onboard stack.
#   airdock_io         MAVLink 2 framing + messages + autopilot logic, UBX, geodetic, GNSS time,
#                      camera frames over UDP (frame_stream), serial/UDP byte transports
#                      (no third-party dependency; also armhf + fuzz)
#   airdock_io_camera  V4L2 capture through OpenCV videoio (only when OpenCV is found and the
#                      fuzz build is off)
add_library(airdock_io
  src/mavlink_frame.cpp
  src/mavlink_messages.cpp
  src/autopilot.cpp
  src/ubx.cpp
  src/gnss_time.cpp
  src/geodetic.cpp
  src/transport.cpp
  src/frame_stream.cpp
  src/mcap_writer.cpp
  src/foxglove_json.cpp
  src/plot_csv.cpp
  src/sha256.cpp
  src/mavlink_signing.cpp)
target_include_directories(airdock_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(airdock_io PUBLIC airdock_common)
airdock_warnings(airdock_io)
target_compile_options(airdock_io PRIVATE -Wconversion -Wsign-conversion)
if(AIRDOCK_FUZZ)
  # Coverage feedback and sanitizers inside the library the harnesses drive.
  target_compile_options(airdock_io PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
endif()

# OpenCV: Debian ships OpenCVConfig.cmake only in the libopencv-dev meta package, so fall back to
# the per-module -dev packages' headers and libraries (as onboard/perception does). Optional: the
# armhf cross build has no OpenCV and builds airdock_io without the camera.
if(NOT AIRDOCK_FUZZ)
  find_package(OpenCV QUIET COMPONENTS core videoio imgcodecs)
  if(OpenCV_FOUND)
    set(_io_cv_inc ${OpenCV_INCLUDE_DIRS})
    set(_io_cv_libs opencv_core opencv_videoio)
    set(_io_cv_codecs opencv_imgcodecs)
  else()
    find_path(AIRDOCK_IO_OPENCV_INCLUDE opencv2/videoio.hpp PATH_SUFFIXES opencv4)
    find_library(AIRDOCK_IO_OPENCV_core opencv_core)
    find_library(AIRDOCK_IO_OPENCV_videoio opencv_videoio)
    find_library(AIRDOCK_IO_OPENCV_imgcodecs opencv_imgcodecs)
    if(AIRDOCK_IO_OPENCV_INCLUDE AND AIRDOCK_IO_OPENCV_core AND AIRDOCK_IO_OPENCV_videoio)
      set(_io_cv_inc ${AIRDOCK_IO_OPENCV_INCLUDE})
      set(_io_cv_libs ${AIRDOCK_IO_OPENCV_core} ${AIRDOCK_IO_OPENCV_videoio})
      set(_io_cv_codecs ${AIRDOCK_IO_OPENCV_imgcodecs})
    endif()
  endif()
  if(_io_cv_libs)
    add_library(airdock_io_camera src/camera_capture.cpp)
    target_include_directories(airdock_io_camera PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_include_directories(airdock_io_camera SYSTEM PUBLIC ${_io_cv_inc})
    target_link_libraries(airdock_io_camera PUBLIC airdock_common ${_io_cv_libs})
    airdock_warnings(airdock_io_camera)
  else()
    message(STATUS "airdock_io_camera: OpenCV videoio not found, camera capture not built")
  endif()
endif()

if(AIRDOCK_TESTS AND NOT AIRDOCK_FUZZ)
  airdock_gtest(io_mavlink_test LABEL onboard SOURCES test/mavlink_test.cpp LIBS airdock_io)
  airdock_gtest(io_autopilot_test LABEL onboard SOURCES test/autopilot_test.cpp LIBS airdock_io)
  airdock_gtest(io_ubx_test LABEL onboard SOURCES test/ubx_test.cpp LIBS airdock_io)
  airdock_gtest(io_gnss_time_test LABEL onboard SOURCES test/gnss_time_test.cpp LIBS airdock_io)
  airdock_gtest(io_geodetic_test LABEL onboard SOURCES test/geodetic_test.cpp LIBS airdock_io)
  airdock_gtest(io_transport_test LABEL onboard SOURCES test/transport_test.cpp LIBS airdock_io)
  airdock_gtest(io_frame_stream_test LABEL onboard SOURCES test/frame_stream_test.cpp
                LIBS airdock_io)
  airdock_gtest(io_mcap_writer_test LABEL onboard SOURCES test/mcap_writer_test.cpp LIBS airdock_io)
  airdock_gtest(io_foxglove_json_test LABEL onboard SOURCES test/foxglove_json_test.cpp
                LIBS airdock_io)
  airdock_gtest(io_plot_csv_test LABEL onboard SOURCES test/plot_csv_test.cpp LIBS airdock_io)
  airdock_gtest(io_sha256_test LABEL onboard SOURCES test/sha256_test.cpp LIBS airdock_io)
  airdock_gtest(io_mavlink_signing_test LABEL onboard SOURCES test/mavlink_signing_test.cpp
                LIBS airdock_io)
  if(TARGET airdock_io_camera AND _io_cv_codecs)
    airdock_gtest(io_camera_test LABEL onboard SOURCES test/camera_capture_test.cpp
                  LIBS airdock_io_camera ${_io_cv_codecs})
  endif()
  if(NOT CMAKE_CROSSCOMPILING)
    add_subdirectory(interop)
  endif()
endif()

if(NOT AIRDOCK_FUZZ)
  airdock_benchmark(io_parsers_bench SOURCES bench/io_parsers_bench.cpp LIBS airdock_io)
endif()

if(AIRDOCK_FUZZ)
  add_subdirectory(fuzz)
endif()
