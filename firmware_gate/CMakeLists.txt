# SPDX-License-Identifier: MIT
# Gate firmware: see firmware_gate/README.md (written with the firmware).
airdock_want(gate want)
if(NOT want)
  return()
endif()
