# SPDX-License-Identifier: MIT
# The gate-logic test vectors cross-built for the Cortex-M4 and run in QEMU (netduinoplus2) with
# semihosting; pass/fail reaches ctest through qemu's exit status (label gate-qemu).
airdock_gate_image(gate_qemu_tests SOURCES qemu_main.cpp semihost.cpp node_scenario.cpp
                   LIBS airdock_gate_vectors STACK 8192)
target_include_directories(gate_qemu_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

if(NOT AIRDOCK_TESTS)
  return()
endif()
find_program(AIRDOCK_QEMU_SYSTEM_ARM qemu-system-arm REQUIRED)
set(qemu timeout 300 ${AIRDOCK_QEMU_SYSTEM_ARM} -M netduinoplus2 -nographic -monitor none
    -serial null)
add_test(NAME gate_qemu_logic_vectors
         COMMAND ${qemu} -semihosting-config enable=on,target=native
                 -kernel $<TARGET_FILE:gate_qemu_tests>)
set_tests_properties(gate_qemu_logic_vectors PROPERTIES LABELS gate-qemu TIMEOUT 360)
# Instructions per control-loop step, counted by QEMU (-icount shift=0): worst must be < 8400.
add_test(NAME gate_qemu_instruction_count
         COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_BINARY_DIR}/gate_icount.txt -DLIMIT=8400
                 "-DCMD=${AIRDOCK_QEMU_SYSTEM_ARM};-M;netduinoplus2;-nographic;-monitor;none;-serial;null;-icount;shift=0;-semihosting-config;enable=on,target=native,arg=gate,arg=count;-kernel;$<TARGET_FILE:gate_qemu_tests>"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/icount_check.cmake)
set_tests_properties(gate_qemu_instruction_count PROPERTIES LABELS gate-qemu TIMEOUT 360)
