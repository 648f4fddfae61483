# SPDX-License-Identifier: MIT
# The onboard stack (Linux companion computer). Each subfolder is one part with its own library:
#   core/        estimation, planning, control, mission (Eigen only)
#   perception/  AprilTag detection, pose, calibration (OpenCV + apriltag)
#   io/          MAVLink 2, UBX, V4L2 camera capture (libjpeg-turbo for MJPG)
#   gatelink/    SocketCAN / UDP link to the gate
#   app/         dock_onboard, dock_replay
# All of it cross-builds for arm64 / armhf against a Debian sysroot (toolchains/sysroot.sh).
# A part builds when its folder exists and AIRDOCK_PARTS wants it.
foreach(part core perception io gatelink app)
  airdock_want(${part} want)
  if(want AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
