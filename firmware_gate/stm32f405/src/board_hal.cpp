// SPDX-License-Identifier: MIT
#include "board_hal.hpp"

#include "gate/stm32/clock.hpp"
#include "gate/stm32/iwdg.hpp"
#include "gate/stm32/pinmap.hpp"
#include "gatecan/gatecan.hpp"

namespace airdock::gate::stm32 {

namespace {
constexpr std::uint32_t kParamsMagic = 0x47415445u;  // "GATE"
constexpr std::uint32_t kParamWords = 2 + gatecan::kParamCount + 1;
}  // namespace

BoardHal::BoardHal()
    : pwm_(bus_),
      can_(bus_),
      hx_(bus_, pins::kHx711Dout, pins::kHx711Sck),
      adc_(bus_, pins::kFastAdc, pins::kFastAdcChannel),
      backup_(bus_),
      flash_(bus_) {}

void BoardHal::note(const Status& s) {
  if (!s) {
    fault_ = true;
    last_error_ = s.error();
  }
}

void BoardHal::init(std::uint16_t servo_period_us, bool fast_adc, bool latch_fitted,
                    bool feedback_fitted) {
  reset_cause_ = read_and_clear_reset_cause(bus_);
  backup_.init();
  boot_count_ = backup_.count_boot();
  // On failure the chip runs on the 16 MHz HSI and every prescaler below is computed for it;
  // the fault is reported (FAULT state, GateInfo page Clock).
  const ClockInit ci = init_clock(bus_);
  clocks_ = ci.clocks;
  note(ci.status);
  note(us_clock_init(bus_, clocks_));
  gpio_config(bus_, pins::kServoPwm, PinMode::kAlternate, Pull::kNone, pins::kServoAf);
  note(pwm_.init(ServoPwmConfig{servo_period_us, 500, 2500}, clocks_));
  gpio_config(bus_, pins::kCanRx, PinMode::kAlternate, Pull::kUp, pins::kCanAf);
  gpio_config(bus_, pins::kCanTx, PinMode::kAlternate, Pull::kNone, pins::kCanAf);
  constexpr std::uint16_t ids[] = {
      static_cast<std::uint16_t>(gatecan::MsgId::GateCommand),
      static_cast<std::uint16_t>(gatecan::MsgId::OnboardHeartbeat),
      static_cast<std::uint16_t>(gatecan::MsgId::ParamSet),
      static_cast<std::uint16_t>(gatecan::MsgId::ParamGet),
      // The bench injection ID passes the filter in both builds, so the flight build can see,
      // count and refuse it (rather than it vanishing silently in hardware).
      static_cast<std::uint16_t>(gatecan::MsgId::BenchLoadCell)};
  const Status cs = can_.init(ids, sizeof ids / sizeof ids[0], clocks_.apb1_hz);
  can_ok_ = cs.has_value();
  note(cs);
  fast_adc_ = fast_adc;
  if (fast_adc) {
    adc_.init(clocks_.apb2_hz);
  } else {
    hx_.init();
  }
  latch_fitted_ = latch_fitted;
  feedback_fitted_ = feedback_fitted;
  if (latch_fitted) gpio_config(bus_, pins::kLatchSwitch, PinMode::kInput, Pull::kUp);
  if (feedback_fitted) {
    gpio_config(bus_, pins::kServoFeedback, PinMode::kAnalog);
    if (!fast_adc) adc_.init(clocks_.apb2_hz);
  }
}

void BoardHal::start_watchdog() {
  note(iwdg_start(bus_));
}

bool BoardHal::loadcell_read(std::int32_t& counts) {
  if (fast_adc_) {
    const auto v = adc_.read_channel(pins::kFastAdcChannel);
    if (!v) {
      note(unexpected(v.error()));
      return false;
    }
    counts = *v;
    return true;
  }
  if (!hx_.ready()) return false;
  counts = hx_.read();
  return true;
}

bool BoardHal::servo_feedback_deg(float& deg) {
  if (!feedback_fitted_) return false;
  const auto v = adc_.read_channel(pins::kServoFeedbackChannel);
  if (!v) {
    note(unexpected(v.error()));
    return false;
  }
  // Servo potentiometer over its 180 deg mechanical range, 0 V at the open end (board wiring).
  deg = static_cast<float>(*v) * (180.0f / 4095.0f);
  return true;
}

bool BoardHal::latch_switch(bool& closed) {
  if (!latch_fitted_) return false;
  closed = !gpio_read(bus_, pins::kLatchSwitch);  // switch to GND, pull-up
  return true;
}

hal::CanStatus BoardHal::can_status() {
  hal::CanStatus s;
  if (!can_ok_) {
    s.bus_off = true;  // never synchronised: as good as bus-off
    return s;
  }
  const CanErrorState e = can_.error_state();
  if (e.last_error_code != 0 && e.last_error_code != last_lec_) ++bus_errors_;
  last_lec_ = e.last_error_code;
  s.bus_off = e.bus_off;
  s.tec = e.tec;
  s.rec = e.rec;
  s.errors = bus_errors_ + can_.overruns();
  return s;
}

bool BoardHal::params_load(gatecan::ParamValues& p) {
  const auto* w = reinterpret_cast<const std::uint32_t*>(static_cast<std::uintptr_t>(kCalibAddr));
  if (w[0] != kParamsMagic || w[1] != gatecan::kParamCount) return false;
  const std::uint32_t crc =
      gatecan::crc32_ieee(reinterpret_cast<const std::uint8_t*>(w), 4u * (kParamWords - 1));
  if (crc != w[kParamWords - 1]) return false;
  for (std::size_t i = 0; i < gatecan::kParamCount; ++i)
    p.v[i] = static_cast<std::int32_t>(w[2 + i]);
  return true;
}

bool BoardHal::params_store(const gatecan::ParamValues& p) {
  std::uint32_t w[kParamWords];
  w[0] = kParamsMagic;
  w[1] = gatecan::kParamCount;
  for (std::size_t i = 0; i < gatecan::kParamCount; ++i)
    w[2 + i] = static_cast<std::uint32_t>(p.v[i]);
  w[kParamWords - 1] =
      gatecan::crc32_ieee(reinterpret_cast<const std::uint8_t*>(w), 4u * (kParamWords - 1));
  const Status st = flash_.rewrite(kCalibSector, kCalibAddr, w, kParamWords);
  if (!st) last_error_ = st.error();
  return st.has_value();
}

bool BoardHal::driver_fault() {
  const bool f = fault_;
  fault_ = false;
  return f;
}

}  // namespace airdock::gate::stm32
