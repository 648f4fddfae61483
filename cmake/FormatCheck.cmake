# SPDX-License-Identifier: MIT
# Fails when a tracked C/C++ file of ours differs from what clang-format (the repo's
# .clang-format) makes of it. Run as: cmake -DROOT=<tree> -DCLANG_FORMAT=<exe> -P FormatCheck.cmake
# Fix with: git ls-files '*.cpp' '*.hpp' '*.h' '*.c' | xargs clang-format -i
execute_process(COMMAND git ls-files *.cpp *.hpp *.h *.c *.cc WORKING_DIRECTORY ${ROOT}
                OUTPUT_VARIABLE files RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0)
  # Not a git checkout (e.g. a source tarball): check every source file instead.
  file(GLOB_RECURSE files RELATIVE ${ROOT} ${ROOT}/common/*.[ch]pp ${ROOT}/firmware_gate/*.[ch]pp
       ${ROOT}/onboard/*.[ch]pp ${ROOT}/hil_tests/*.[ch]pp)
else()
  string(REPLACE "\n" ";" files "${files}")
endif()
list(LENGTH files n)
if(n EQUAL 0)
  message(FATAL_ERROR "format_check found no source files under ${ROOT}")
endif()
execute_process(COMMAND ${CLANG_FORMAT} --dry-run -Werror ${files} WORKING_DIRECTORY ${ROOT}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "clang-format differences:\n${err}\nFix with: git ls-files '*.cpp' '*.hpp' '*.h' '*.c' | xargs clang-format -i")
endif()
message(STATUS "format_check: ${n} files formatted")
