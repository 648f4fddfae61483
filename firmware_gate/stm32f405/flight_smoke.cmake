# SPDX-License-Identifier: MIT
# Boots gate_flight.elf on QEMU's netduinoplus2 (which leaves RCC, GPIO, bxCAN and flash as
# unimplemented devices that read 0) with -d unimp, and checks from QEMU's access log that: the
# HSE poll gave up after exactly its bound (kPollHse reads of RCC_CR, plus the HSEON
# read-modify-write and the fallback's PLLON/HSEON clear), the bxCAN INAK poll after kPollShort
# reads of CAN_MSR (CAN is brought up on the HSI fallback's exact 16 MHz bit timing), the LSI
# poll after its bound, and that the 1 kHz loop then kept running (watchdog reloads 0xAAAA
# written to IWDG_KR, which QEMU labels I2S2ext) instead of hanging or faulting. (The fallback's
# timer, PWM, CAN and ADC prescalers are checked against the register fakes, drivers_test.cpp.)
#
# Judged on the guest's progress, never on the host's speed: QEMU runs in the background with
# -icount (instructions drive virtual time, so the guest's timers and loop pacing do not depend
# on the host) and the script waits until the guest has written MIN_KICKS watchdog reloads - by
# then every bounded poll before the loop has run to its end - and only then stops QEMU (by the
# PID it started). SAFETY_S of host time is a safety net for a guest that makes no progress at
# all; reaching it fails with the progress seen, never with a count cut short.
if(NOT MIN_KICKS)
  set(MIN_KICKS 200)
endif()
if(NOT SAFETY_S)
  set(SAFETY_S 300)
endif()
get_filename_component(log ${ELF} DIRECTORY)
set(log ${log}/flight_smoke_unimp.log)
file(REMOVE ${log})
set(kick_re "unimplemented device write (size 4, offset 0x000, value 0x0000aaaa)")
execute_process(
  COMMAND sh -c "
${QEMU} -M netduinoplus2 -nographic -monitor none -serial null -icount shift=4,sleep=off \
  -d unimp -D ${log} -kernel ${ELF} >/dev/null 2>&1 &
pid=$!
waited=0
while :; do
  sleep 1
  waited=$((waited + 1))
  kicks=$(grep -cF '${kick_re}' ${log} 2>/dev/null || true)
  if [ \"\${kicks:-0}\" -ge ${MIN_KICKS} ]; then echo \"guest progress: $kicks watchdog reloads after \${waited} s of host time\"; break; fi
  if ! kill -0 $pid 2>/dev/null; then echo \"qemu exited early\"; exit 3; fi
  if [ $waited -ge ${SAFETY_S} ]; then echo \"safety net: \${kicks:-0} watchdog reloads in ${SAFETY_S} s of host time\"; kill $pid; wait $pid; exit 4; fi
done
kill $pid
wait $pid 2>/dev/null
exit 0"
  OUTPUT_VARIABLE progress RESULT_VARIABLE rc)
message("${progress}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the flight image made no progress in QEMU (${rc})")
endif()
execute_process(COMMAND sh -c "sort ${log} | uniq -c" OUTPUT_VARIABLE out)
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
message("RCC_CR reads ${rcc_cr} (expect ${HSE_BOUND}+2), CAN_MSR reads ${can_msr} (expect ${SHORT_BOUND}), RCC_CSR reads ${rcc_csr}, watchdog reloads ${kicks}")
# RCC_CR: HSEON read-modify-write, the HSERDY bound, the fallback's read-modify-write.
math(EXPR want_cr "${HSE_BOUND} + 2")
if(NOT rcc_cr EQUAL want_cr)
  message(FATAL_ERROR "HSE poll not bounded as designed")
endif()
if(NOT can_msr EQUAL SHORT_BOUND)
  message(FATAL_ERROR "bxCAN INAK poll not bounded as designed")
endif()
if(rcc_csr LESS SHORT_BOUND)
  message(FATAL_ERROR "LSI poll not reached")
endif()
if(kicks LESS MIN_KICKS)
  message(FATAL_ERROR "the control loop did not run after the failed bring-up")
endif()
file(REMOVE ${log})
