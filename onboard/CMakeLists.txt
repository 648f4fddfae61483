# SPDX-License-Identifier: MIT
# The onboard stack (Linux companion computer). Each subfolder is one part with its own library:
#   core/        estimation, planning, control, mission (Eigen only; also built for armhf)
#   perception/  AprilTag detection, pose, calibration (OpenCV + apriltag)
#   io/          MAVLink 2, UBX, camera capture adapters
#   gatelink/    SocketCAN / UDP link to the gate
#   app/         dock_onboard, dock_replay
# A part builds when its folder exists and AIRDOCK_PARTS wants it.
foreach(part core perception io gatelink app)
  airdock_want(${part} want)
  if(want AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
