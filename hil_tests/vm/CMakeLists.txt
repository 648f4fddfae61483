# SPDX-License-Identifier: MIT
# hil_tests/vm: SocketCAN tests in a QEMU VM (Debian's generic kernel + vcan), since the build
# host's kernel may have no CAN. One boot runs the whole batch (fixture test `vm_boot`); each case
# is then its own ctest entry (label `vm`) that reads its result from the boot's console log.
# Only the boot is skipped (exit 77) and only when qemu cannot start.
find_program(AIRDOCK_CANSEND cansend)
find_program(AIRDOCK_CANDUMP candump)
if(NOT AIRDOCK_CANSEND OR NOT AIRDOCK_CANDUMP)
  message(WARNING "vm: can-utils (cansend, candump) not found; the vm tests need them (apt-get install can-utils)")
  return()
endif()

set(run_dir ${CMAKE_CURRENT_BINARY_DIR}/run)
set(bins ${AIRDOCK_CANSEND} ${AIRDOCK_CANDUMP})
# The VM cases (GoogleTest names, or AIRDOCK_CASE names printed by vm_batch.sh).
set(cases VmSmoke.CansendCandump)
if(TARGET gatelink_vm_tests AND TARGET dock_gate_emulator)
  list(APPEND bins $<TARGET_FILE:gatelink_vm_tests> $<TARGET_FILE:dock_gate_emulator>)
  if(TARGET dock_gate)
    list(APPEND bins $<TARGET_FILE:dock_gate>)
    list(APPEND cases VmCli.DockGateStatusOverVcan)
  endif()
  include(${CMAKE_SOURCE_DIR}/onboard/gatelink/test/vm_cases.cmake OPTIONAL RESULT_VARIABLE have_cases)
  if(have_cases)
    list(APPEND cases ${GATELINK_VM_CASES})
  endif()
else()
  message(STATUS "vm: gatelink_vm_tests or dock_gate_emulator not built; only the VM smoke case runs")
endif()

set(bin_args "")
foreach(b IN LISTS bins)
  list(APPEND bin_args --bin ${b})
endforeach()
add_test(NAME vm_boot
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vm_run.sh --out ${run_dir}
                 --script ${CMAKE_CURRENT_SOURCE_DIR}/vm_batch.sh --timeout 100 ${bin_args})
set_tests_properties(vm_boot PROPERTIES LABELS vm TIMEOUT 150 SKIP_RETURN_CODE 77
                     FIXTURES_SETUP airdock_vm RESOURCE_LOCK airdock_vm)
foreach(c IN LISTS cases)
  add_test(NAME vm.${c} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vm_case.sh ${run_dir}/console.log ${c})
  set_tests_properties(vm.${c} PROPERTIES LABELS vm TIMEOUT 10 SKIP_RETURN_CODE 77
                       FIXTURES_REQUIRED airdock_vm)
endforeach()
