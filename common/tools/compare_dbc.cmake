# SPDX-License-Identifier: MIT
# Runs the DBC generator and fails when its output differs from the committed DBC.
execute_process(COMMAND ${TOOL} OUTPUT_VARIABLE generated RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gatecan_dbc failed: ${rc}")
endif()
file(READ ${EXPECTED} committed)
if(NOT generated STREQUAL committed)
  message(FATAL_ERROR "common/gatecan.dbc is out of date with messages.hpp; regenerate it with\n"
                      "  build/host/common/gatecan_dbc > common/gatecan.dbc")
endif()
message(STATUS "gatecan.dbc matches the header")
