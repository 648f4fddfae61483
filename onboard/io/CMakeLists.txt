# SPDX-License-Identifier: MIT
# onboard/io: the adapters at the edges of the onboard stack.
#   airdock_io         MAVLink 2 framing + messages + autopilot logic, UBX, geodetic, GNSS time,
#                      camera frames over UDP (frame_stream), serial/UDP byte transports
#                      (no third-party dependency; also armhf + fuzz)
#   airdock_io_image   8-bit grey images from YUYV, GREY, JPEG / MJPG (libjpeg-turbo's TurboJPEG)
#                      and .pgm / .jpg files
#   airdock_io_camera  V4L2 capture (linux/videodev2.h, mmap streaming) to grey frames
#   Both only when libturbojpeg is found and the fuzz build is off; no OpenCV.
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

# libjpeg-turbo's TurboJPEG (Debian libturbojpeg0-dev; in a cross build from the sysroot).
if(NOT AIRDOCK_FUZZ)
  find_path(AIRDOCK_TURBOJPEG_INCLUDE turbojpeg.h)
  find_library(AIRDOCK_TURBOJPEG_LIB turbojpeg)
  if(AIRDOCK_TURBOJPEG_INCLUDE AND AIRDOCK_TURBOJPEG_LIB)
    add_library(airdock_io_image src/gray_image.cpp)
    target_include_directories(airdock_io_image PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_include_directories(airdock_io_image SYSTEM PRIVATE ${AIRDOCK_TURBOJPEG_INCLUDE})
    target_link_libraries(airdock_io_image PUBLIC airdock_common PRIVATE ${AIRDOCK_TURBOJPEG_LIB})
    airdock_warnings(airdock_io_image)
    add_library(airdock_io_camera src/camera_capture.cpp)
    target_include_directories(airdock_io_camera PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(airdock_io_camera PUBLIC airdock_common airdock_io_image)
    airdock_warnings(airdock_io_camera)
  else()
    message(STATUS "airdock_io_camera: libturbojpeg not found (libturbojpeg0-dev), camera capture "
                   "not built")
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
  if(TARGET airdock_io_camera)
    airdock_gtest(io_gray_image_test LABEL onboard SOURCES test/gray_image_test.cpp
                  LIBS airdock_io_image ${AIRDOCK_TURBOJPEG_LIB})
    target_include_directories(io_gray_image_test SYSTEM PRIVATE ${AIRDOCK_TURBOJPEG_INCLUDE})
    airdock_gtest(io_camera_test LABEL onboard SOURCES test/camera_capture_test.cpp
                  LIBS airdock_io_camera)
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
