# SPDX-License-Identifier: MIT
# STM32F405 images: gate_flight (the flight firmware) and gate_bench (accepts injected load-cell
# samples over CAN), both checked at link time against 32 KiB flash / 8 KiB RAM and for the
# absence of malloc/new; .elf/.bin/.hex/.map and -fstack-usage files beside each; a `flash`
# target (OpenOCD + ST-Link) and the image check test (sizes, heap symbols, stack frames).
execute_process(COMMAND git -C ${CMAKE_SOURCE_DIR} rev-parse --short=8 HEAD
                OUTPUT_VARIABLE git_rev OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT git_rev)
  set(git_rev 0)
endif()

foreach(variant flight bench)
  airdock_gate_image(gate_${variant} BUDGET SOURCES src/main.cpp src/board_hal.cpp
                     LIBS airdock_gate_logic airdock_gate_drivers)
  target_compile_definitions(gate_${variant} PRIVATE AIRDOCK_BUILD_ID=0x${git_rev}u)
endforeach()
target_compile_definitions(gate_bench PRIVATE AIRDOCK_GATE_BENCH=1)

find_program(AIRDOCK_OPENOCD openocd)
if(AIRDOCK_OPENOCD)
  add_custom_target(flash
    COMMAND ${AIRDOCK_OPENOCD} -f interface/stlink.cfg -f target/stm32f4x.cfg
            -c "program $<TARGET_FILE:gate_flight> verify reset exit"
    DEPENDS gate_flight USES_TERMINAL COMMENT "flashing gate_flight.elf over ST-Link")
  add_custom_target(flash-bench
    COMMAND ${AIRDOCK_OPENOCD} -f interface/stlink.cfg -f target/stm32f4x.cfg
            -c "program $<TARGET_FILE:gate_bench> verify reset exit"
    DEPENDS gate_bench USES_TERMINAL COMMENT "flashing gate_bench.elf over ST-Link")
else()
  add_custom_target(flash
    COMMAND ${CMAKE_COMMAND} -E echo "openocd not found: apt-get install openocd, then reconfigure"
    COMMAND ${CMAKE_COMMAND} -E false)
endif()

# An image that calls malloc/new: never built by default; the test below expects its link to fail.
airdock_gate_image(gate_heap_probe SOURCES src/heap_probe.cpp)
set_target_properties(gate_heap_probe PROPERTIES EXCLUDE_FROM_ALL ON)

if(AIRDOCK_TESTS)
  add_test(NAME gate_no_heap_link_check
           COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target gate_heap_probe)
  set_tests_properties(gate_no_heap_link_check PROPERTIES LABELS gate-qemu
                       PASS_REGULAR_EXPRESSION "undefined reference to `__wrap_(malloc|_Znwj)")
  find_program(AIRDOCK_QEMU_SYSTEM_ARM qemu-system-arm REQUIRED)
  add_test(NAME gate_flight_boots_in_qemu
           COMMAND ${CMAKE_COMMAND} -DQEMU=${AIRDOCK_QEMU_SYSTEM_ARM} -DELF=$<TARGET_FILE:gate_flight>
                   -DMIN_KICKS=200 -DSAFETY_S=300 -DHSE_BOUND=500000 -DSHORT_BOUND=50000
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/flight_smoke.cmake)
  # TIMEOUT: a safety net above the script's own (SAFETY_S), never the verdict.
  set_tests_properties(gate_flight_boots_in_qemu PROPERTIES LABELS gate-qemu TIMEOUT 400)
  add_test(NAME gate_image_check
           COMMAND ${CMAKE_COMMAND} -DSIZE=${CMAKE_SIZE} -DNM=${CMAKE_NM} -DOBJDUMP=${CMAKE_OBJDUMP}
                   -DIMAGES=$<TARGET_FILE:gate_flight>,$<TARGET_FILE:gate_bench>
                   -DSU_DIR=${PROJECT_BINARY_DIR}/firmware_gate -DBIN_DIR=${PROJECT_BINARY_DIR}
                   -DSTACK_SCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/stack_depth.py -DSTACK_RESERVED=2048 -DOUT=${CMAKE_BINARY_DIR}/gate_image.txt
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/image_check.cmake)
  set_tests_properties(gate_image_check PROPERTIES LABELS gate-qemu)
endif()
