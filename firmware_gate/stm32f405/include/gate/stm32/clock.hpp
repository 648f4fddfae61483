// SPDX-License-Identifier: MIT
// System clock: 168 MHz from the 8 MHz HSE crystal through the main PLL (RM0090 §6.2-6.3), or,
// when the crystal or the PLL fails, the 16 MHz HSI with every prescaler at /1.
// Sequence (RM0090 §6.3.2, §3.5.1, §5.4.1): HSEON -> wait HSERDY; PWR clock on, VOS scale 1;
// FLASH 5 wait states + prefetch + I/D caches (read back: the new latency must be in effect
// before the clock goes up); AHB /1, APB1 /4 (42 MHz), APB2 /2 (84 MHz); PLL M=8 N=336 P=2 Q=7
// written read-modify-write (the reserved PLLCFGR bits keep their reset value, §7.3.2);
// PLLON -> wait PLLRDY; VOSRDY; SW = PLL -> wait SWS = PLL.
// Each wait is bounded. On any failure the clock tree is put back into a known HSI state
// (SW = HSI and wait SWS = HSI, PLL and HSE off, AHB/APB1/APB2 /1, flash 0 wait states, which
// RM0090 §3.5.1 table 10 allows up to 30 MHz at 2.7-3.6 V; the latency is lowered only after the
// switch) and init_clock() returns those clocks with the error: every peripheral prescaler
// (microsecond timer, servo PWM, CAN bit timing, ADC clock) is computed from the Clocks that
// init_clock() returns, never from the design's 168 MHz, and the gate reports the fallback
// (GateInfo page Clock, driver fault).
#pragma once

#include "gate/stm32/bus.hpp"
#include "gate/stm32/rm0090.hpp"

namespace airdock::gate::stm32 {

enum class ClockSource : std::uint8_t { kHsePll = 0, kHsiFallback = 1 };

// The clocks the peripherals actually run on.
struct Clocks {
  ClockSource source;
  std::uint32_t sysclk_hz;
  std::uint32_t hclk_hz;
  std::uint32_t apb1_hz;  // PCLK1: bxCAN, TIM2/TIM3 (through the timer multiplier)
  std::uint32_t apb2_hz;  // PCLK2: ADC
  // RM0090 §6.2: the APBx timer clock is PCLKx when the APB prescaler is 1, else 2 x PCLKx.
  [[nodiscard]] constexpr std::uint32_t apb1_timer_hz() const {
    return apb1_hz == hclk_hz ? apb1_hz : 2u * apb1_hz;
  }
};

struct PllDesign {
  static constexpr std::uint32_t kHseHz = 8'000'000;
  static constexpr std::uint32_t kHsiHz = 16'000'000;  // RM0090 §6.2.2
  static constexpr std::uint32_t kPllM = 8, kPllN = 336, kPllP = 2, kPllQ = 7;
  static constexpr std::uint32_t kVcoInHz = kHseHz / kPllM;
  static constexpr std::uint32_t kVcoHz = kVcoInHz * kPllN;
  static constexpr std::uint32_t kSysclkHz = kVcoHz / kPllP;
  static constexpr std::uint32_t kUsbHz = kVcoHz / kPllQ;
  static constexpr std::uint32_t kFlashWaitStates = 5;  // 150..168 MHz at 2.7-3.6 V (table 10)
  static constexpr std::uint32_t pllcfgr_fields() {
    return kPllM | (kPllN << 6) | (((kPllP / 2) - 1) << 16) | rm::rcc::PLLCFGR_SRC_HSE |
           (kPllQ << 24);
  }
};
// RM0090 §6.3.2: VCO input 1..2 MHz, VCO output 100..432 MHz, SYSCLK <= 168 MHz, USB 48 MHz.
static_assert(PllDesign::kVcoInHz >= 1'000'000 && PllDesign::kVcoInHz <= 2'000'000);
static_assert(PllDesign::kVcoHz >= 100'000'000 && PllDesign::kVcoHz <= 432'000'000);
static_assert(PllDesign::kSysclkHz == 168'000'000);
static_assert(PllDesign::kUsbHz == 48'000'000);
static_assert((PllDesign::pllcfgr_fields() & ~rm::rcc::PLLCFGR_FIELDS) == 0);

inline constexpr Clocks kPllClocks{ClockSource::kHsePll, PllDesign::kSysclkHz, PllDesign::kSysclkHz,
                                   PllDesign::kSysclkHz / 4, PllDesign::kSysclkHz / 2};
inline constexpr Clocks kHsiClocks{ClockSource::kHsiFallback, PllDesign::kHsiHz, PllDesign::kHsiHz,
                                   PllDesign::kHsiHz, PllDesign::kHsiHz};
// Datasheet (DS8626, general operating conditions): f_PCLK1 <= 42 MHz, f_PCLK2 <= 84 MHz.
static_assert(kPllClocks.apb1_hz <= 42'000'000 && kPllClocks.apb2_hz <= 84'000'000);
static_assert(kPllClocks.apb1_timer_hz() == 84'000'000 && kHsiClocks.apb1_timer_hz() == 16'000'000);

struct ClockInit {
  Clocks clocks;  // what the chip runs on now
  Status status;  // the error that caused a fallback to HSI, or success
};

template <class Bus>
void clock_fall_back_to_hsi(Bus& b) {
  using namespace rm;
  modify(b, rcc::CFGR, rcc::CFGR_SW_MASK, rcc::CFGR_SW_HSI);
  // HSI is the reset clock and is never switched off here, so this wait only fails on a chip
  // that is already broken; the tree below is then still the best guess.
  (void)poll(b, rcc::CFGR, rcc::CFGR_SWS_MASK, rcc::CFGR_SWS_HSI, kPollShort);
  clear_bits(b, rcc::CR, rcc::CR_PLLON | rcc::CR_HSEON);
  modify(b, rcc::CFGR, rcc::CFGR_PRESC_MASK, 0u);  // HPRE, PPRE1, PPRE2 = /1
  b.write(flash::ACR, 0u | flash::ACR_PRFTEN | flash::ACR_ICEN | flash::ACR_DCEN);
}

template <class Bus>
Status clock_try_pll(Bus& b) {
  using namespace rm;
  set_bits(b, rcc::CR, rcc::CR_HSEON);
  if (!poll(b, rcc::CR, rcc::CR_HSERDY, rcc::CR_HSERDY, kPollHse)) {
    return unexpected(DriverError::kHseTimeout);
  }
  set_bits(b, rcc::APB1ENR, rcc::APB1ENR_PWR);
  set_bits(b, pwr::CR, pwr::CR_VOS);
  b.write(flash::ACR,
          PllDesign::kFlashWaitStates | flash::ACR_PRFTEN | flash::ACR_ICEN | flash::ACR_DCEN);
  if ((b.read(flash::ACR) & flash::ACR_LATENCY_MASK) != PllDesign::kFlashWaitStates) {
    return unexpected(DriverError::kFlashLatency);
  }
  modify(b, rcc::CFGR, rcc::CFGR_PRESC_MASK,
         rcc::CFGR_HPRE_DIV1 | rcc::CFGR_PPRE1_DIV4 | rcc::CFGR_PPRE2_DIV2);
  modify(b, rcc::PLLCFGR, rcc::PLLCFGR_FIELDS, PllDesign::pllcfgr_fields());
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

template <class Bus>
ClockInit init_clock(Bus& b) {
  Status st = clock_try_pll(b);
  if (st) return ClockInit{kPllClocks, st};
  clock_fall_back_to_hsi(b);
  return ClockInit{kHsiClocks, st};
}

}  // namespace airdock::gate::stm32
