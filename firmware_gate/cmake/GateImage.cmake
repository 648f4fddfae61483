# SPDX-License-Identifier: MIT
# airdock_gate_image(<name> SOURCES ... LIBS ... [BUDGET]): a bare-metal STM32F405 image
# <name>.elf with startup code, the gate linker script, a map file, .bin and .hex beside it.
# BUDGET: link-time checks of flash <= 32 KiB and RAM (data + bss + stack) <= 8 KiB.
# Every image links with --wrap on every allocator symbol and no __wrap_ definitions: a call to
# malloc/new that survives --gc-sections is a link error (see gate.ld).
include_guard(GLOBAL)
set(AIRDOCK_GATE_LD ${CMAKE_CURRENT_LIST_DIR}/../stm32f405/gate.ld)
set(AIRDOCK_GATE_STARTUP ${CMAKE_CURRENT_LIST_DIR}/../stm32f405/src/startup.cpp)

set(AIRDOCK_GATE_NO_HEAP "")
foreach(sym malloc _malloc_r free _free_r calloc _calloc_r realloc _realloc_r _sbrk _sbrk_r
        _Znwj _Znaj _ZdlPv _ZdaPv _ZdlPvj _ZdaPvj)
  list(APPEND AIRDOCK_GATE_NO_HEAP "-Wl,--wrap=${sym}")
endforeach()

function(airdock_gate_image name)
  cmake_parse_arguments(A "BUDGET" "STACK" "SOURCES;LIBS" ${ARGN})
  if(NOT A_STACK)
    set(A_STACK 2048)
  endif()
  add_executable(${name} ${A_SOURCES} ${AIRDOCK_GATE_STARTUP})
  target_link_libraries(${name} PRIVATE ${A_LIBS})
  airdock_embedded_flags(${name})
  target_compile_options(${name} PRIVATE -fstack-usage -fcallgraph-info=su)
  set(map ${CMAKE_CURRENT_BINARY_DIR}/${name}.map)
  target_link_options(${name} PRIVATE -T${AIRDOCK_GATE_LD} -nostartfiles --specs=nano.specs
                      --specs=nosys.specs -Wl,--gc-sections -Wl,-Map=${map} -Wl,--print-memory-usage
                      ${AIRDOCK_GATE_NO_HEAP} -Wl,--defsym=AIRDOCK_STACK_SIZE=${A_STACK})
  if(A_BUDGET)
    target_link_options(${name} PRIVATE -Wl,--defsym=AIRDOCK_FLASH_BUDGET=32768
                        -Wl,--defsym=AIRDOCK_RAM_BUDGET=8192)
  endif()
  set_target_properties(${name} PROPERTIES SUFFIX .elf LINK_DEPENDS ${AIRDOCK_GATE_LD})
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${name}> ${CMAKE_CURRENT_BINARY_DIR}/${name}.bin
    COMMAND ${CMAKE_OBJCOPY} -O ihex $<TARGET_FILE:${name}> ${CMAKE_CURRENT_BINARY_DIR}/${name}.hex
    COMMAND ${CMAKE_SIZE} $<TARGET_FILE:${name}>
    VERBATIM)
endfunction()
