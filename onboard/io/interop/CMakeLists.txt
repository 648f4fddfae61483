# SPDX-License-Identifier: MIT
# Interop tests (label `interop`) against peers nobody here wrote:
#   MAVLink: npm node-mavlink (pinned by package-lock.json; ./dock runs `npm ci` here)
#   UBX:     Debian's python3-gps (gps/ubx.py) run by /usr/bin/python3
find_program(AIRDOCK_NODE node)
set(AIRDOCK_DEBIAN_PYTHON /usr/bin/python3)

add_executable(mavlink_peer mavlink_peer.cpp)
target_link_libraries(mavlink_peer PRIVATE airdock_io)
airdock_warnings(mavlink_peer)

if(AIRDOCK_NODE)
  foreach(mode crc ours node signing)
    add_test(NAME io_interop_mavlink_${mode}
             COMMAND ${AIRDOCK_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/mavlink_interop.js ${mode}
                     $<TARGET_FILE:mavlink_peer>)
    set_tests_properties(io_interop_mavlink_${mode} PROPERTIES LABELS "interop" TIMEOUT 60)
  endforeach()
else()
  message(WARNING "node not found: MAVLink interop tests not registered (install nodejs)")
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ubx_gpsd.py)
  add_executable(ubx_peer ubx_peer.cpp)
  target_link_libraries(ubx_peer PRIVATE airdock_io)
  airdock_warnings(ubx_peer)
  add_test(NAME io_interop_ubx_gpsd
           COMMAND ${AIRDOCK_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/ubx_gpsd.py
                   $<TARGET_FILE:ubx_peer>)
  set_tests_properties(io_interop_ubx_gpsd PROPERTIES LABELS "interop" TIMEOUT 60)
endif()
