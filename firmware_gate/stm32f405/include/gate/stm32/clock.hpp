// SPDX-License-Identifier: MIT
// System clock: 168 MHz from the 8 MHz HSE crystal through the main PLL (RM0090 §6.2-6.3).
// Sequence (RM0090 §6.3.2, §3.5.1, §5.4.1): HSEON -> wait HSERDY; PWR clock on, VOS scale 1;
// FLASH 5 wait states + prefetch + I/D caches (read back: the new latency must be in effect
// before the clock goes up); AHB /1, APB1 /4 (42 MHz), APB2 /2 (84 MHz); PLL M=8 N=336 P=2 Q=7;
// PLLON -> wait PLLRDY; SW = PLL -> wait SWS = PLL; VOSRDY checked once the PLL runs.
// Each wait is bounded and fails with its own DriverError; on failure the chip keeps running
// from HSI (16 MHz) and the caller reports the fault.
#pragma once

#include "gate/stm32/bus.hpp"
#include "gate/stm32/rm0090.hpp"

namespace airdock::gate::stm32 {

struct ClockTree {
  static constexpr std::uint32_t kHseHz = 8'000'000;
  static constexpr std::uint32_t kPllM = 8, kPllN = 336, kPllP = 2, kPllQ = 7;
  static constexpr std::uint32_t kVcoInHz = kHseHz / kPllM;
  static constexpr std::uint32_t kVcoHz = kVcoInHz * kPllN;
  static constexpr std::uint32_t kSysclkHz = kVcoHz / kPllP;
  static constexpr std::uint32_t kUsbHz = kVcoHz / kPllQ;
  static constexpr std::uint32_t kApb1Hz = kSysclkHz / 4;
  static constexpr std::uint32_t kApb2Hz = kSysclkHz / 2;
  static constexpr std::uint32_t kApb1TimerHz = kApb1Hz * 2;  // APB prescaler != 1: x2 (§6.2)
  static constexpr std::uint32_t kFlashWaitStates = 5;        // 150..168 MHz at 2.7-3.6 V
};
// RM0090 §6.3.2: VCO input 1..2 MHz, VCO output 100..432 MHz, SYSCLK <= 168 MHz, USB 48 MHz.
static_assert(ClockTree::kVcoInHz >= 1'000'000 && ClockTree::kVcoInHz <= 2'000'000);
static_assert(ClockTree::kVcoHz >= 100'000'000 && ClockTree::kVcoHz <= 432'000'000);
static_assert(ClockTree::kSysclkHz == 168'000'000);
static_assert(ClockTree::kUsbHz == 48'000'000);
static_assert(ClockTree::kApb1Hz == 42'000'000 && ClockTree::kApb1Hz <= 42'000'000);
static_assert(ClockTree::kApb2Hz <= 84'000'000);

template <class Bus>
Status init_clock_168mhz(Bus& b) {
  using namespace rm;
  set_bits(b, rcc::CR, rcc::CR_HSEON);
  if (!poll(b, rcc::CR, rcc::CR_HSERDY, rcc::CR_HSERDY, kPollHse)) {
    return unexpected(DriverError::kHseTimeout);
  }
  set_bits(b, rcc::APB1ENR, rcc::APB1ENR_PWR);
  set_bits(b, pwr::CR, pwr::CR_VOS);
  b.write(flash::ACR,
          ClockTree::kFlashWaitStates | flash::ACR_PRFTEN | flash::ACR_ICEN | flash::ACR_DCEN);
  if ((b.read(flash::ACR) & flash::ACR_LATENCY_MASK) != ClockTree::kFlashWaitStates) {
    return unexpected(DriverError::kFlashLatency);
  }
  modify(b, rcc::CFGR, rcc::CFGR_PRESC_MASK,
         rcc::CFGR_HPRE_DIV1 | rcc::CFGR_PPRE1_DIV4 | rcc::CFGR_PPRE2_DIV2);
  b.write(rcc::PLLCFGR, ClockTree::kPllM | (ClockTree::kPllN << 6) |
                            (((ClockTree::kPllP / 2) - 1) << 16) | rcc::PLLCFGR_SRC_HSE |
                            (ClockTree::kPllQ << 24));
  set_bits(b, rcc::CR, rcc::CR_PLLON);
  if (!poll(b, rcc::CR, rcc::CR_PLLRDY, rcc::CR_PLLRDY, kPollShort)) {
    return unexpected(DriverError::kPllTimeout);
  }
  if (!poll(b, pwr::CSR, pwr::CSR_VOSRDY, pwr::CSR_VOSRDY, kPollShort)) {
    return unexpected(DriverError::kVosTimeout);
  }
  modify(b, rcc::CFGR, rcc::CFGR_SW_MASK, rcc::CFGR_SW_PLL);
  if (!poll(b, rcc::CFGR, rcc::CFGR_SWS_MASK, rcc::CFGR_SWS_PLL, kPollShort)) {
    return unexpected(DriverError::kSwitchTimeout);
  }
  return {};
}

}  // namespace airdock::gate::stm32
