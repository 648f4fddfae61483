# SPDX-License-Identifier: MIT
# Boots gate_flight.elf on QEMU's netduinoplus2 (which leaves RCC, GPIO, bxCAN and flash as
# unimplemented devices that read 0) for a few seconds with -d unimp, and checks from QEMU's
# access log that: the HSE poll gave up after exactly its bound (kPollHse + 1 reads of RCC_CR,
# one of them the HSEON read-modify-write), the bxCAN INAK poll after kPollShort reads of
# CAN_MSR, the LSI poll after its bound, and that the 1 kHz loop then kept running (watchdog
# reloads 0xAAAA written to IWDG_KR, which QEMU labels I2S2ext) instead of hanging or faulting.
execute_process(
  COMMAND sh -c "timeout ${SECONDS} ${QEMU} -M netduinoplus2 -nographic -monitor none -serial null -d unimp -D /dev/stderr -kernel ${ELF} 2>&1 >/dev/null | sort | uniq -c"
  OUTPUT_VARIABLE out RESULT_VARIABLE rc)
message("${out}")
function(count_of pattern outvar)
  if(out MATCHES " *([0-9]+) ${pattern}")
    set(${outvar} ${CMAKE_MATCH_1} PARENT_SCOPE)
  else()
    set(${outvar} 0 PARENT_SCOPE)
  endif()
endfunction()
count_of("RCC: unimplemented device read  \\(size 4, offset 0x000\\)" rcc_cr)
count_of("CAN1: unimplemented device read  \\(size 4, offset 0x004\\)" can_msr)
count_of("RCC: unimplemented device read  \\(size 4, offset 0x074\\)" rcc_csr)
count_of("[A-Za-z0-9]+: unimplemented device write \\(size 4, offset 0x000, value 0x0000aaaa\\)" kicks)
message("RCC_CR reads ${rcc_cr} (expect ${HSE_BOUND}+1), CAN_MSR reads ${can_msr} (expect ${SHORT_BOUND}), RCC_CSR reads ${rcc_csr}, watchdog reloads ${kicks}")
math(EXPR want_cr "${HSE_BOUND} + 1")
if(NOT rcc_cr EQUAL want_cr)
  message(FATAL_ERROR "HSE poll not bounded as designed")
endif()
if(NOT can_msr EQUAL SHORT_BOUND)
  message(FATAL_ERROR "bxCAN INAK poll not bounded as designed")
endif()
if(rcc_csr LESS SHORT_BOUND)
  message(FATAL_ERROR "LSI poll not reached")
endif()
if(kicks LESS 100)
  message(FATAL_ERROR "the control loop did not run after the failed bring-up")
endif()
