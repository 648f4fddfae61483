# SPDX-License-Identifier: MIT
# The version every airdock program prints for --version: `git describe --tags --always --dirty`
# at configure time (the project's VERSION alone when the tree is not a git checkout), written
# into one generated header, <airdock/version.hpp>. Target airdock_program carries it together
# with the shared --help / --version / exit-2-on-usage-error helpers (common/program/airdock/).
include_guard(GLOBAL)

find_package(Git QUIET)
set(AIRDOCK_GIT_DESCRIBE "")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --tags --always --dirty
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE AIRDOCK_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET RESULT_VARIABLE _airdock_git_rc)
  if(NOT _airdock_git_rc EQUAL 0)
    set(AIRDOCK_GIT_DESCRIBE "")
  endif()
endif()
if(AIRDOCK_GIT_DESCRIBE STREQUAL "")
  set(AIRDOCK_VERSION_STRING "${PROJECT_VERSION}")
else()
  set(AIRDOCK_VERSION_STRING "${PROJECT_VERSION} (${AIRDOCK_GIT_DESCRIBE})")
endif()
# The Debian package's version: PROJECT_VERSION, plus the commit when there is one (dpkg orders
# 0.1.0+gdf086ed after 0.1.0).
if(AIRDOCK_GIT_DESCRIBE STREQUAL "")
  set(AIRDOCK_DEB_VERSION "${PROJECT_VERSION}")
else()
  string(REGEX REPLACE "[^A-Za-z0-9.+~]" "." _airdock_deb_suffix "${AIRDOCK_GIT_DESCRIBE}")
  set(AIRDOCK_DEB_VERSION "${PROJECT_VERSION}+g${_airdock_deb_suffix}")
endif()
set(AIRDOCK_GENERATED_INCLUDE ${CMAKE_BINARY_DIR}/generated/include)
configure_file(${CMAKE_CURRENT_LIST_DIR}/version.hpp.in ${AIRDOCK_GENERATED_INCLUDE}/airdock/version.hpp
               @ONLY)
# For ./dock package: the version the .deb gets.
file(WRITE ${CMAKE_BINARY_DIR}/airdock-version.txt "${AIRDOCK_DEB_VERSION}\n")
message(STATUS "airdock version ${AIRDOCK_VERSION_STRING}")

add_library(airdock_program INTERFACE)
target_include_directories(airdock_program INTERFACE ${AIRDOCK_GENERATED_INCLUDE}
                                                     ${PROJECT_SOURCE_DIR}/common/program)
