# SPDX-License-Identifier: MIT
# Runs the QEMU image in counting mode, keeps its report in OUT, and fails when the worst
# control-loop step (gate::step or GateNode::iterate) needs LIMIT instructions or more.
execute_process(COMMAND timeout 300 ${CMD} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
file(WRITE ${OUT} "${out}")
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "QEMU image failed (exit ${rc})")
endif()
string(REGEX MATCHALL "WORST [^\n]*instructions=[0-9]+" worst "${out}")
if(NOT worst)
  message(FATAL_ERROR "no WORST line in the QEMU output")
endif()
foreach(line IN LISTS worst)
  string(REGEX REPLACE ".*instructions=([0-9]+)" "\\1" n "${line}")
  if(n GREATER_EQUAL LIMIT)
    message(FATAL_ERROR "${line}: not below ${LIMIT}")
  endif()
endforeach()
