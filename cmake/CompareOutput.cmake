# SPDX-License-Identifier: MIT
# A generated file in the tree must equal what its generator prints now:
#   cmake -DTOOL=<program> -DARGS=<arg;...> -DEXPECTED=<file> -DREGENERATE=<command> -P CompareOutput.cmake
execute_process(COMMAND ${TOOL} ${ARGS} OUTPUT_VARIABLE generated RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${TOOL} ${ARGS} failed: ${rc}")
endif()
file(READ ${EXPECTED} committed)
if(NOT generated STREQUAL committed)
  message(FATAL_ERROR "${EXPECTED} is out of date with its generator; regenerate it with\n"
                      "  ${REGENERATE}")
endif()
message(STATUS "${EXPECTED} matches ${TOOL} ${ARGS}")
