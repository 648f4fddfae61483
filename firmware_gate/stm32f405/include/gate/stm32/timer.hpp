// SPDX-License-Identifier: MIT
// Timers (RM0090 §18): TIM2 as the free-running 32-bit microsecond clock, TIM3 channel 1 as the
// servo PWM. Both count 1 us ticks from the APB1 timer clock the chip actually runs on
// (CK_CNT = f_CK_PSC / (PSC + 1), §18.3.1): 84 MHz on the PLL (PSC = 83), 16 MHz on the HSI
// fallback (PSC = 15). A timer clock that is not a whole number of MHz cannot give an exact
// 1 us tick; timer_psc() then reports it and the caller faults.
// Servo PWM: 50 Hz (20 000 us period, analog servos) or 333 Hz (3 003 us, digital servos);
// PWM mode 1 with preload (OC1PE, ARPE), so a new pulse width takes effect at the next period
// start and never produces a runt pulse. Pulse widths are clamped to [min, max] set at init.
#pragma once

#include "gate/stm32/bus.hpp"
#include "gate/stm32/clock.hpp"
#include "gate/stm32/rm0090.hpp"

namespace airdock::gate::stm32 {

inline constexpr std::uint32_t kTimerTickHz = 1'000'000;
// PSC for a 1 us tick from `clocks`; exact is false when the timer clock is not n x 1 MHz.
struct TimerPrescaler {
  std::uint32_t psc;
  bool exact;
};
constexpr TimerPrescaler timer_psc(const Clocks& clocks) {
  const std::uint32_t f = clocks.apb1_timer_hz();
  const std::uint32_t div = f / kTimerTickHz;
  return TimerPrescaler{div == 0 ? 0u : div - 1u,
                        div != 0 && div * kTimerTickHz == f && div <= 0x10000u};
}
static_assert(timer_psc(kPllClocks).psc == 83 && timer_psc(kPllClocks).exact);
static_assert(timer_psc(kHsiClocks).psc == 15 && timer_psc(kHsiClocks).exact);

template <class Bus>
Status us_clock_init(Bus& b, const Clocks& clocks) {
  using namespace rm;
  const TimerPrescaler p = timer_psc(clocks);
  set_bits(b, rcc::APB1ENR, rcc::APB1ENR_TIM2);
  b.write(tim::kTim2 + tim::PSC, p.psc);
  b.write(tim::kTim2 + tim::ARR, 0xFFFFFFFFu);
  b.write(tim::kTim2 + tim::EGR, tim::EGR_UG);  // load PSC now (it is buffered)
  b.write(tim::kTim2 + tim::CR1, tim::CR1_CEN);
  if (!p.exact) return unexpected(DriverError::kTimerClock);
  return {};
}

template <class Bus>
std::uint32_t us_clock_now(Bus& b) {
  return b.read(rm::tim::kTim2 + rm::tim::CNT);
}

struct ServoPwmConfig {
  std::uint16_t period_us = 20'000;  // 20 000 (50 Hz) or 3 003 (333 Hz)
  std::uint16_t min_pulse_us = 500;
  std::uint16_t max_pulse_us = 2'500;
};

template <class Bus>
class ServoPwm {
 public:
  explicit ServoPwm(Bus& b) : b_(b) {}
  Status init(const ServoPwmConfig& c, const Clocks& clocks) {
    using namespace rm;
    cfg_ = c;
    const TimerPrescaler p = timer_psc(clocks);
    const std::uint32_t t = tim::kTim3;
    set_bits(b_, rcc::APB1ENR, rcc::APB1ENR_TIM3);
    b_.write(t + tim::CR1, 0);
    b_.write(t + tim::PSC, p.psc);
    b_.write(t + tim::ARR, static_cast<std::uint32_t>(c.period_us) - 1u);
    b_.write(t + tim::CCR1, 0);  // no pulse until commanded
    modify(b_, t + tim::CCMR1, tim::CCMR1_OC1_MASK, tim::CCMR1_OC1M_PWM1 | tim::CCMR1_OC1PE);
    set_bits(b_, t + tim::CCER, tim::CCER_CC1E);
    b_.write(t + tim::EGR, tim::EGR_UG);
    b_.write(t + tim::CR1, tim::CR1_ARPE | tim::CR1_CEN);
    if (!p.exact) return unexpected(DriverError::kTimerClock);
    return {};
  }
  // 0 = no pulse (servo unpowered hold); otherwise clamped to [min, max].
  std::uint16_t set_pulse_us(std::uint16_t us) {
    if (us != 0) {
      if (us < cfg_.min_pulse_us) us = cfg_.min_pulse_us;
      if (us > cfg_.max_pulse_us) us = cfg_.max_pulse_us;
      if (us >= cfg_.period_us) us = static_cast<std::uint16_t>(cfg_.period_us - 1u);
    }
    b_.write(rm::tim::kTim3 + rm::tim::CCR1, us);
    return us;
  }

 private:
  Bus& b_;
  ServoPwmConfig cfg_{};
};

}  // namespace airdock::gate::stm32
