// SPDX-License-Identifier: MIT
// Flash sector erase and word programming (RM0090 §3.6): the calibration sector (sector 2,
// 0x08008000, 16 KiB). Written only while the gate is OPEN (the caller checks
// gate::config_writable). Sequence: wait !BSY; unlock (KEYR = KEY1, KEY2; LOCK must read 0);
// clear old error flags; erase: PSIZE = x32, SER, SNB, STRT, wait !BSY (up to 0.5 s: the
// `kick` callback keeps the watchdog fed), check SR errors; program: PG, one word, wait !BSY,
// check errors, read back; finally LOCK. Any failure locks the flash again and returns the
// error. Runs from flash: the CPU stalls on fetches during erase of *another* sector only
// briefly (RM0090 §3.5: reads are stalled while BSY).
#pragma once

#include "gate/stm32/bus.hpp"
#include "gate/stm32/rm0090.hpp"

namespace airdock::gate::stm32 {

inline constexpr std::uint32_t kCalibSector = 2;
inline constexpr std::uint32_t kCalibAddr = 0x08008000u;

template <class Bus>
class Flash {
 public:
  explicit Flash(Bus& b) : b_(b) {}

  // Erases `sector` and writes `n` words from `words` at `addr` (inside that sector).
  Status rewrite(std::uint32_t sector, std::uint32_t addr, const std::uint32_t* words,
                 std::uint32_t n, void (*kick)() = nullptr) {
    using namespace rm;
    Status st = unlock();
    if (st) st = erase(sector, kick);
    for (std::uint32_t i = 0; st && i < n; ++i) st = program(addr + 4u * i, words[i]);
    set_bits(b_, flash::CR, flash::CR_LOCK);
    return st;
  }

 private:
  Status wait_idle(std::uint32_t limit, void (*kick)()) {
    // Poll in slices so the watchdog is kicked during a long erase.
    constexpr std::uint32_t kSlice = 10'000;
    for (std::uint32_t done = 0; done < limit; done += kSlice) {
      if (poll(b_, rm::flash::SR, rm::flash::SR_BSY, 0u, kSlice)) return {};
      if (kick != nullptr) kick();
    }
    return unexpected(DriverError::kFlashBusy);
  }
  Status unlock() {
    using namespace rm;
    if (!wait_idle(kPollShort, nullptr)) return unexpected(DriverError::kFlashBusy);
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
  Status erase(std::uint32_t sector, void (*kick)()) {
    using namespace rm;
    modify(b_, flash::CR, flash::CR_PSIZE_MASK | flash::CR_SNB_MASK | flash::CR_PG,
           flash::CR_PSIZE_X32 | flash::CR_SER | (sector << flash::CR_SNB_SHIFT));
    set_bits(b_, flash::CR, flash::CR_STRT);
    Status st = wait_idle(kPollErase, kick);
    clear_bits(b_, flash::CR, flash::CR_SER | flash::CR_SNB_MASK);
    if (!st) return st;
    return check_errors();
  }
  Status program(std::uint32_t addr, std::uint32_t word) {
    using namespace rm;
    modify(b_, flash::CR, flash::CR_PSIZE_MASK | flash::CR_SER, flash::CR_PSIZE_X32 | flash::CR_PG);
    b_.write(addr, word);
    Status st = wait_idle(kPollShort, nullptr);
    clear_bits(b_, flash::CR, flash::CR_PG);
    if (!st) return st;
    if (Status e = check_errors(); !e) return e;
    if (b_.read(addr) != word) return unexpected(DriverError::kFlashVerify);
    return {};
  }

  Bus& b_;
};

}  // namespace airdock::gate::stm32
