# SPDX-License-Identifier: MIT
# The bench (host only):
#   world/   the simulated world: zipline leader, multirotor, wind, sensors, contact
#   camera/  the synthetic camera that renders the AprilTag for the real detector
#   bench/   scenarios, the dock_bench runner, campaigns, plots
#   sil/     software-in-the-loop server: the simulated vehicle behind real protocols
#   vm/      the QEMU VM with a vcan-capable kernel for SocketCAN tests
# A part builds when its folder exists and AIRDOCK_PARTS wants it.
foreach(part world camera bench sil vm)
  airdock_want(${part} want)
  if(want AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
