# SPDX-License-Identifier: MIT
# Interop of airdock's flight logs with @mcap/core (npm, pinned by package-lock.json; ./dock runs
# `npm ci` here): the MCAP dock_onboard writes beside its raw log and dock_replay --mcap rebuilds,
# read by both of the library's readers and compared with the run's CSV (label interop). The SIL
# and bench variants are registered in hil_tests/sil (they need dock_bench).
find_program(AIRDOCK_NODE node)
if(AIRDOCK_NODE)
  add_test(NAME app_interop_mcap_flight
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mcap_interop.sh flight
                   $<TARGET_FILE:dock_onboard> $<TARGET_FILE:dock_replay>
                   $<TARGET_FILE:fake_autopilot> ${CMAKE_CURRENT_BINARY_DIR}/mcap-flight)
  set_tests_properties(app_interop_mcap_flight PROPERTIES LABELS "interop" TIMEOUT 60)
else()
  message(WARNING "node not found: MCAP interop tests not registered (install nodejs)")
endif()
