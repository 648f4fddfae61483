// SPDX-License-Identifier: MIT
// Flash sector erase and word programming (RM0090 §3.6): the calibration sector (sector 2,
// 0x08008000, 16 KiB). Written only while the gate is OPEN (the caller checks
// gate::config_writable). Sequence: wait !BSY; unlock (KEYR = KEY1, KEY2; LOCK must read 0);
// clear old error flags; erase: PSIZE = x32, SER, SNB, STRT, wait !BSY, check SR errors;
// program: PG, one word, wait !BSY, check errors, read back; finally LOCK. Any failure locks the
// flash again and returns the error.
//
// The erase and the watchdog (why erase_and_wait() runs from RAM):
//  - A 16 KiB sector erase at x32 parallelism takes 250 ms typ, 500 ms max (datasheet DS8626,
//    flash memory programming table, t_ERASE16KB); the IWDG fires after 400 x 8 / f_LSI =
//    68..188 ms (LSI 17..47 kHz, iwdg.hpp).
//  - The F405 has one flash bank: any read of the flash while BSY is set stalls the bus until the
//    operation ends (RM0090 §3.5). A wait loop in flash would stall on its own instruction
//    fetches (the ART cache may or may not hold it) and the watchdog would fire mid-erase.
//  - So the part that runs while the erase is in progress - setting STRT, polling BSY, reading
//    the microsecond timer, reloading the IWDG - is one function placed in .ramfunc (copied to
//    SRAM by the startup code, gate.ld) that calls nothing (the image check disassembles
//    .ramfunc and fails on any branch out of it). The alternative, stretching the IWDG prescaler
//    to /256 for the erase, would leave the loop stalled in flash anyway (its iteration-count
//    bound then measures nothing) and would loosen the watchdog to 2.2..6 s exactly when the
//    chip does something unusual; the RAM function keeps the 68 ms watchdog armed throughout.
//  - The wait is bounded by the microsecond timer (TIM2), not by an iteration count that
//    depends on the CPU clock: EraseLimits::timeout_us = 1 s, twice the datasheet maximum, so
//    an in-spec erase never reports busy. The IWDG is reloaded only when TIM2 has advanced by
//    EraseLimits::kick_every_us = 10 ms since the last reload, so a stopped timer cannot keep a
//    hung chip alive: it stops the reloads and the watchdog resets. An iteration cap
//    (EraseLimits::iteration_cap: >= 1 s at 168 MHz even at one cycle per iteration) ends the
//    loop even then. A timeout returns to flash code while BSY may still be set: the CPU then
//    stalls there until the erase ends, or the watchdog resets it. No interrupts are enabled on
//    the gate, so nothing else fetches from flash.
// Programming one word takes 16 us typ, 100 us max (same table): the stall is harmless and the
// program wait stays in flash.
#pragma once

#include "gate/stm32/bus.hpp"
#include "gate/stm32/rm0090.hpp"

#if defined(__arm__)
// long_call: SRAM (0x2000_0000) is out of BL range from flash (0x0800_0000).
#define AIRDOCK_RAMFUNC __attribute__((section(".ramfunc"), noinline, long_call))
#else
#define AIRDOCK_RAMFUNC
#endif

namespace airdock::gate::stm32 {

inline constexpr std::uint32_t kCalibSector = 2;
inline constexpr std::uint32_t kCalibAddr = 0x08008000u;

struct EraseLimits {
  std::uint32_t timeout_us = 1'000'000;  // 2 x the 500 ms datasheet maximum
  std::uint32_t kick_every_us = 10'000;  // well inside the 68 ms IWDG minimum
  std::uint32_t iteration_cap = 168'000'000;
};
inline constexpr std::uint32_t kEraseMaxUs = 500'000;  // datasheet t_ERASE16KB max, x32
static_assert(EraseLimits{}.timeout_us > kEraseMaxUs);

// STRT, then wait for !BSY by the microsecond timer, reloading the IWDG every kick_every_us of
// timer time (see the file comment). True when BSY cleared. Always inlined: on the MCU it runs
// inside the .ramfunc specialisation and must not call into flash.
template <class Bus>
__attribute__((always_inline)) inline bool erase_wait_loop(Bus& b, std::uint32_t cr,
                                                           const EraseLimits& limits) {
  using namespace rm;
  b.write(flash::CR, cr | flash::CR_STRT);
  const std::uint32_t start = b.read(tim::kTim2 + tim::CNT);
  std::uint32_t last_kick = start;
  for (std::uint32_t i = 0; i < limits.iteration_cap; ++i) {
    if ((b.read(flash::SR) & flash::SR_BSY) == 0) return true;
    const std::uint32_t now = b.read(tim::kTim2 + tim::CNT);
    if (now - last_kick >= limits.kick_every_us) {
      b.write(iwdg::KR, iwdg::KEY_RELOAD);
      last_kick = now;
    }
    if (now - start >= limits.timeout_us) return false;
  }
  return false;
}

template <class Bus>
class Flash {
 public:
  explicit Flash(Bus& b, EraseLimits limits = {}) : b_(b), limits_(limits) {}

  // Erases `sector` and writes `n` words from `words` at `addr` (inside that sector).
  Status rewrite(std::uint32_t sector, std::uint32_t addr, const std::uint32_t* words,
                 std::uint32_t n) {
    using namespace rm;
    Status st = unlock();
    if (st) st = erase(sector);
    for (std::uint32_t i = 0; st && i < n; ++i) st = program(addr + 4u * i, words[i]);
    set_bits(b_, flash::CR, flash::CR_LOCK);
    return st;
  }

  // Sets STRT on an erase already configured in FLASH_CR (`cr`: the value with SER and SNB)
  // and waits for !BSY (erase_wait_loop). On the MCU this is Flash<Mmio>'s specialisation in
  // drivers.cpp, placed in .ramfunc (GCC ignores a section attribute on a template's implicit
  // instantiation, so the RAM copy is an explicit specialisation with the same loop inlined).
  bool erase_and_wait(std::uint32_t cr) { return erase_wait_loop(b_, cr, limits_); }

 private:
  Status wait_idle(std::uint32_t limit) {
    if (!poll(b_, rm::flash::SR, rm::flash::SR_BSY, 0u, limit)) {
      return unexpected(DriverError::kFlashBusy);
    }
    return {};
  }
  Status unlock() {
    using namespace rm;
    if (!wait_idle(kPollShort)) return unexpected(DriverError::kFlashBusy);
    if (b_.read(flash::CR) & flash::CR_LOCK) {
      b_.write(flash::KEYR, flash::KEY1);
      b_.write(flash::KEYR, flash::KEY2);
    }
    if (b_.read(flash::CR) & flash::CR_LOCK) return unexpected(DriverError::kFlashLocked);
    b_.write(flash::SR, flash::SR_ERRORS | flash::SR_EOP);  // rc_w1: clear stale flags
    return {};
  }
  Status check_errors() {
    if (b_.read(rm::flash::SR) & rm::flash::SR_ERRORS) {
      return unexpected(DriverError::kFlashProgram);
    }
    return {};
  }
  Status erase(std::uint32_t sector) {
    using namespace rm;
    const std::uint32_t cr =
        (b_.read(flash::CR) & ~(flash::CR_PSIZE_MASK | flash::CR_SNB_MASK | flash::CR_PG)) |
        flash::CR_PSIZE_X32 | flash::CR_SER | (sector << flash::CR_SNB_SHIFT);
    b_.write(flash::CR, cr);
    const bool idle = erase_and_wait(cr);
    clear_bits(b_, flash::CR, flash::CR_SER | flash::CR_SNB_MASK);
    if (!idle) return unexpected(DriverError::kFlashBusy);
    return check_errors();
  }
  Status program(std::uint32_t addr, std::uint32_t word) {
    using namespace rm;
    modify(b_, flash::CR, flash::CR_PSIZE_MASK | flash::CR_SER, flash::CR_PSIZE_X32 | flash::CR_PG);
    b_.write(addr, word);
    Status st = wait_idle(kPollShort);
    clear_bits(b_, flash::CR, flash::CR_PG);
    if (!st) return st;
    if (Status e = check_errors(); !e) return e;
    if (b_.read(addr) != word) return unexpected(DriverError::kFlashVerify);
    return {};
  }

  Bus& b_;
  EraseLimits limits_;
};

#if defined(__arm__)
template <>
AIRDOCK_RAMFUNC bool Flash<Mmio>::erase_and_wait(std::uint32_t cr);
#endif

}  // namespace airdock::gate::stm32
