// SPDX-License-Identifier: MIT
// Register access for the STM32F405 drivers. Every driver is a template over a Bus with
//   std::uint32_t read(std::uint32_t addr); void write(std::uint32_t addr, std::uint32_t v);
// On the MCU the Bus is Mmio (volatile loads and stores, inlined to single instructions); in host
// tests it is a register fake that records every access and answers polls (tests/fake_bus.hpp),
// so the RM0090 sequences are checked in order and every poll is shown to give up.
// Every poll is bounded by an iteration count and ends in a specific DriverError; nothing spins
// forever. Iteration limits assume >= 4 CPU cycles per iteration (one peripheral read).
#pragma once

#include <cstdint>

#include "airdock/expected.hpp"

namespace airdock::gate::stm32 {

enum class DriverError : std::uint8_t {
  kNone,
  kHseTimeout,       // HSERDY never set: crystal missing or not oscillating
  kVosTimeout,       // PWR VOSRDY never set
  kPllTimeout,       // PLLRDY never set
  kSwitchTimeout,    // SWS never reported the PLL as system clock
  kFlashLatency,     // FLASH_ACR LATENCY read back wrong (RM0090 §3.5.1)
  kCanInitTimeout,   // INAK never set after INRQ
  kCanSyncTimeout,   // INAK never cleared: no 11 recessive bits (bus stuck dominant / no
                     // transceiver)
  kCanSleepTimeout,  // SLAK never cleared
  kLsiTimeout,       // LSIRDY never set
  kIwdgTimeout,      // IWDG PVU/RVU never cleared
  kFlashBusy,        // BSY never cleared
  kFlashLocked,      // LOCK still set after the key sequence
  kFlashProgram,     // an error flag in FLASH_SR after erase/program
  kFlashVerify,      // read-back differs
  kAdcTimeout,       // EOC never set
  kCanBitTiming,     // no exact 1 Mbit/s bit timing from the APB1 clock: CAN left off
  kTimerClock,       // timer clock not a whole number of MHz: no exact 1 us tick
  kCount
};
const char* to_string(DriverError e);

using Status = Expected<void, DriverError>;

// Memory-mapped I/O on the target. irq_save/irq_restore mask interrupts (PRIMASK) around
// timing-critical bit-banging; spin() is a bounded busy wait of n NOPs.
struct Mmio {
#if defined(__arm__)
  static std::uint32_t irq_save() {
    std::uint32_t primask;
    asm volatile("mrs %0, primask\n cpsid i" : "=r"(primask)::"memory");
    return primask;
  }
  static void irq_restore(std::uint32_t primask) {
    asm volatile("msr primask, %0" ::"r"(primask) : "memory");
  }
  static void spin(std::uint32_t n) {
    for (std::uint32_t i = 0; i < n; ++i) asm volatile("nop");
  }
#endif
  // always_inline: the flash erase wait runs from RAM (.ramfunc) and must not call into flash.
  __attribute__((always_inline)) static std::uint32_t read(std::uint32_t addr) {
    return *reinterpret_cast<volatile std::uint32_t*>(static_cast<std::uintptr_t>(addr));
  }
  __attribute__((always_inline)) static void write(std::uint32_t addr, std::uint32_t v) {
    *reinterpret_cast<volatile std::uint32_t*>(static_cast<std::uintptr_t>(addr)) = v;
  }
};

template <class Bus>
void set_bits(Bus& b, std::uint32_t addr, std::uint32_t bits) {
  b.write(addr, b.read(addr) | bits);
}
template <class Bus>
void clear_bits(Bus& b, std::uint32_t addr, std::uint32_t bits) {
  b.write(addr, b.read(addr) & ~bits);
}
template <class Bus>
void modify(Bus& b, std::uint32_t addr, std::uint32_t clear, std::uint32_t set) {
  b.write(addr, (b.read(addr) & ~clear) | set);
}

// Reads `addr` until (value & mask) == want, at most `limit` times. Returns true on success.
template <class Bus>
bool poll(Bus& b, std::uint32_t addr, std::uint32_t mask, std::uint32_t want, std::uint32_t limit) {
  for (std::uint32_t i = 0; i < limit; ++i) {
    if ((b.read(addr) & mask) == want) return true;
  }
  return false;
}

inline constexpr std::uint32_t kPollShort = 50'000;  // register handshakes (~ms)
inline constexpr std::uint32_t kPollHse = 500'000;   // crystal start-up, ~100 ms at 16 MHz

}  // namespace airdock::gate::stm32
