// SPDX-License-Identifier: MIT
#include "gate/stm32/bus.hpp"
#include "gate/stm32/flash.hpp"

namespace airdock::gate::stm32 {

const char* to_string(DriverError e) {
  switch (e) {
    case DriverError::kNone:
      return "none";
    case DriverError::kHseTimeout:
      return "HSE not ready";
    case DriverError::kVosTimeout:
      return "VOS not ready";
    case DriverError::kPllTimeout:
      return "PLL not locked";
    case DriverError::kSwitchTimeout:
      return "SYSCLK switch to PLL timed out";
    case DriverError::kFlashLatency:
      return "flash latency not applied";
    case DriverError::kCanInitTimeout:
      return "bxCAN did not enter init";
    case DriverError::kCanSyncTimeout:
      return "bxCAN did not synchronise to the bus";
    case DriverError::kCanSleepTimeout:
      return "bxCAN did not leave sleep";
    case DriverError::kLsiTimeout:
      return "LSI not ready";
    case DriverError::kIwdgTimeout:
      return "IWDG registers not updated";
    case DriverError::kFlashBusy:
      return "flash busy timeout";
    case DriverError::kFlashLocked:
      return "flash stayed locked";
    case DriverError::kFlashProgram:
      return "flash erase/program error";
    case DriverError::kFlashVerify:
      return "flash read-back mismatch";
    case DriverError::kAdcTimeout:
      return "ADC conversion timeout";
    case DriverError::kCanBitTiming:
      return "no exact CAN bit timing from the APB1 clock";
    case DriverError::kTimerClock:
      return "timer clock gives no exact 1 us tick";
    case DriverError::kCount:
      break;
  }
  return "?";
}

#if defined(__arm__)
// The flash erase wait, in SRAM (.ramfunc, see flash.hpp); the loop is inlined into it.
template <>
bool Flash<Mmio>::erase_and_wait(std::uint32_t cr) {
  return erase_wait_loop(b_, cr, limits_);
}
#endif

}  // namespace airdock::gate::stm32
