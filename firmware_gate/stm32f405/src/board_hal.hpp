// SPDX-License-Identifier: MIT
// BoardHal: gate::hal::Hal on the reference STM32F405 board (pins in gate/stm32/pinmap.hpp),
// over the register drivers with Mmio. init() brings up the clock tree, the microsecond timer,
// the servo PWM, bxCAN with filters for the O2G IDs, the load-cell front end, backup domain and
// (last) the IWDG; a driver that gives up is remembered and reported through driver_fault()
// (the gate then goes to FAULT, and the status frames say so if CAN came up). Every prescaler
// comes from the clocks init_clock() reports: after an HSE/PLL failure the board runs on the
// 16 MHz HSI with a correct 1 us clock, servo PWM, CAN bit timing and ADC clock, and clocks()
// says so (the node reports it on GateInfo page Clock).
// Parameters live in flash sector 2: [magic, count, values..., CRC-32], rewritten only when the
// node asks (parameter set or calibration while OPEN).
#pragma once

#include "gate/hal.hpp"
#include "gate/stm32/backup.hpp"
#include "gate/stm32/bxcan.hpp"
#include "gate/stm32/flash.hpp"
#include "gate/stm32/iwdg.hpp"
#include "gate/stm32/loadcell.hpp"
#include "gate/stm32/timer.hpp"

namespace airdock::gate::stm32 {

class BoardHal final : public hal::Hal {
 public:
  BoardHal();
  // Brings the board up; servo_period_us from the stored ServoRate parameter.
  void init(std::uint16_t servo_period_us, bool fast_adc, bool latch_fitted, bool feedback_fitted);
  void start_watchdog();
  [[nodiscard]] std::uint32_t reset_cause() const { return reset_cause_; }
  [[nodiscard]] std::uint32_t boot_count() const { return boot_count_; }
  [[nodiscard]] const Clocks& clocks() const { return clocks_; }

  std::uint32_t now_us32() override { return us_clock_now(bus_); }
  bool loadcell_read(std::int32_t& counts) override;
  void servo_set_pulse_us(std::uint16_t us) override { pwm_.set_pulse_us(us); }
  bool servo_feedback_deg(float& deg) override;
  bool latch_switch(bool& closed) override;
  bool can_send(const gatecan::CanFrame& f) override { return can_ok_ && can_.send(f); }
  bool can_receive(gatecan::CanFrame& f) override { return can_ok_ && can_.receive(f); }
  hal::CanStatus can_status() override;
  void watchdog_kick() override { iwdg_kick(bus_); }
  bool backup_latched_closed() override { return backup_.latched_closed(); }
  void backup_set_latched_closed(bool c) override { backup_.set_latched_closed(c); }
  bool params_load(gatecan::ParamValues& p) override;
  bool params_store(const gatecan::ParamValues& p) override;
  bool driver_fault() override;

 private:
  void note(const Status& s);
  Mmio bus_{};
  ServoPwm<Mmio> pwm_;
  BxCan<Mmio> can_;
  Hx711<Mmio> hx_;
  FastAdc<Mmio> adc_;
  Backup<Mmio> backup_;
  Flash<Mmio> flash_;
  Clocks clocks_ = kHsiClocks;  // the reset clock until init_clock() says otherwise
  bool can_ok_ = false;
  bool fast_adc_ = false;
  bool latch_fitted_ = false;
  bool feedback_fitted_ = false;
  bool fault_ = false;
  DriverError last_error_ = DriverError::kNone;
  std::uint32_t reset_cause_ = 0;
  std::uint32_t boot_count_ = 0;
  std::uint32_t bus_errors_ = 0;
  std::uint8_t last_lec_ = 0;
};

}  // namespace airdock::gate::stm32
