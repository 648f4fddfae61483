# SPDX-License-Identifier: MIT
# common/: the CAN protocol (gatecan) shared by the gate firmware and the onboard stack.
# Builds unchanged for the MCU (-fno-exceptions -fno-rtti, no heap) and for Linux.
add_library(airdock_common STATIC src/e2e.cpp src/messages.cpp src/params.cpp src/link.cpp
                                  src/clock.cpp)
target_include_directories(airdock_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
airdock_embedded_flags(airdock_common)

# The golden vectors every side decodes (firmware host tests, onboard, docs/protocol.md decoder).
add_library(airdock_common_golden INTERFACE)
target_compile_definitions(airdock_common_golden INTERFACE
  AIRDOCK_GOLDEN_VECTORS="${CMAKE_CURRENT_SOURCE_DIR}/golden/gatecan_vectors.txt")

if(AIRDOCK_TARGET STREQUAL "gate-mcu")
  return()
endif()

add_executable(gatecan_dbc tools/gatecan_dbc.cpp)
target_link_libraries(gatecan_dbc PRIVATE airdock_common)
airdock_warnings(gatecan_dbc)

if(AIRDOCK_TESTS)
  airdock_gtest(common_e2e_test LABEL common SOURCES tests/e2e_test.cpp LIBS airdock_common)
  airdock_gtest(common_messages_test LABEL common SOURCES tests/messages_test.cpp
                LIBS airdock_common airdock_common_golden)
  airdock_gtest(common_params_test LABEL common SOURCES tests/params_test.cpp LIBS airdock_common)
  target_compile_definitions(common_params_test
                             PRIVATE AIRDOCK_PROTOCOL_MD="${PROJECT_SOURCE_DIR}/docs/protocol.md")
  airdock_gtest(common_link_test LABEL common SOURCES tests/link_test.cpp LIBS airdock_common)
  airdock_gtest(common_clock_test LABEL common SOURCES tests/clock_test.cpp LIBS airdock_common)
  airdock_gtest(common_le_bytes_test LABEL common SOURCES tests/le_bytes_test.cpp
                LIBS airdock_common)
  if(NOT CMAKE_CROSSCOMPILING)
    # The DBC in the tree is exactly what the tool generates from the header.
    add_test(NAME common_dbc_matches_header
             COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:gatecan_dbc>
                     -DEXPECTED=${CMAKE_CURRENT_SOURCE_DIR}/gatecan.dbc
                     "-DREGENERATE=build/host/common/gatecan_dbc > common/gatecan.dbc"
                     -P ${PROJECT_SOURCE_DIR}/cmake/CompareOutput.cmake)
    set_tests_properties(common_dbc_matches_header PROPERTIES LABELS common)
    # A decoder written from docs/protocol.md alone decodes the golden vectors identically.
    find_program(AIRDOCK_DEBIAN_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
    add_test(NAME common_protocol_doc_decoder
             COMMAND ${AIRDOCK_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/doc_decoder.py
                     ${CMAKE_CURRENT_SOURCE_DIR}/golden/gatecan_vectors.txt)
    set_tests_properties(common_protocol_doc_decoder PROPERTIES LABELS common)
    # The DBC read by an independent npm DBC parser (candied, pinned by interop/package-lock.json;
    # ./dock runs `npm ci` there): decodes equal ours on the golden vectors.
    find_program(AIRDOCK_NODE node)
    if(AIRDOCK_NODE)
      add_test(NAME common_interop_dbc
               COMMAND ${AIRDOCK_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/interop/dbc_interop.js
                       ${CMAKE_CURRENT_SOURCE_DIR}/gatecan.dbc
                       ${CMAKE_CURRENT_SOURCE_DIR}/golden/gatecan_vectors.txt)
      set_tests_properties(common_interop_dbc PROPERTIES LABELS interop TIMEOUT 60)
    else()
      message(WARNING "node not found: the DBC interop test is not registered (install nodejs)")
    endif()
  endif()
endif()

if(AIRDOCK_FUZZ AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
