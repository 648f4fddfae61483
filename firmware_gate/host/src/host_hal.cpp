// SPDX-License-Identifier: MIT
#include "gate/host_hal.hpp"

#include <cmath>

namespace airdock::gate::host {

LoadCellSource::LoadCellSource(const LoadCellOptions& o) : o_(o), rng_(o.seed ? o.seed : 1u) {}

micros_t LoadCellSource::period_us() const {
  switch (o_.kind) {
    case LoadCellKind::kHx711_80Hz:
      return 12'500;
    case LoadCellKind::kHx711_10Hz:
      return 100'000;
    case LoadCellKind::kFastAdc1kHz:
      return 1'000;
  }
  return 12'500;
}

bool LoadCellSource::read(micros_t now_us, std::int32_t& counts) {
  if (!connected_ || now_us < next_us_) return false;
  next_us_ = (next_us_ == 0 ? now_us : next_us_) + period_us();
  if (next_us_ <= now_us) next_us_ = now_us + period_us();  // the reader fell behind
  if (!fed_.empty()) {
    counts = fed_.front();
    fed_.pop_front();
    last_ = counts;
    return true;
  }
  if (stuck_) {
    counts = last_;
    return true;
  }
  rng_ ^= rng_ << 13;
  rng_ ^= rng_ >> 17;
  rng_ ^= rng_ << 5;
  const float u = static_cast<float>(rng_ >> 8) * (2.0f / 16777216.0f) - 1.0f;
  const float t = static_cast<float>(now_us) * 1.0e-6f;
  const float f =
      force_n_ + o_.vibration_n * std::sin(6.2831853f * o_.vibration_hz * t) + o_.noise_n * u;
  const bool adc = o_.kind == LoadCellKind::kFastAdc1kHz;
  const std::int32_t chip_noise =
      o_.intrinsic_noise_counts >= 0 ? o_.intrinsic_noise_counts : (adc ? 1 : 30);
  rng_ ^= rng_ << 13;
  rng_ ^= rng_ >> 17;
  rng_ ^= rng_ << 5;
  const auto span = static_cast<std::uint32_t>(2 * chip_noise + 1);
  const double dither = static_cast<double>(static_cast<std::int32_t>(rng_ % span) - chip_noise);
  double c =
      static_cast<double>(o_.zero_counts) + static_cast<double>(f * o_.counts_per_newton) + dither;
  const double lo = adc ? 0.0 : -8388608.0, hi = adc ? 4095.0 : 8388607.0;
  if (c < lo) c = lo;
  if (c > hi) c = hi;
  counts = static_cast<std::int32_t>(std::lround(c));
  last_ = counts;
  return true;
}

void ServoModel::command(std::uint16_t pulse_us, micros_t now_us) {
  update(now_us);
  if (pulse_us == pulse_) return;
  pulse_ = pulse_us;
  if (pulse_us == 0) return;  // no pulse: the servo holds where it is
  float frac =
      static_cast<float>(pulse_us - o_.open_us) / static_cast<float>(o_.closed_us - o_.open_us);
  if (frac < 0.0f) frac = 0.0f;
  if (frac > 1.0f) frac = 1.0f;
  pending_target_ = frac * o_.travel_deg;
  // The timer latches the new compare value at the next period start (preload), then the
  // servo's electronics need the dead time before the motor moves.
  const micros_t p = o_.period_us;
  const micros_t next_edge = (now_us / p + 1) * p;
  move_from_us_ = next_edge + o_.dead_time_us;
  pending_ = true;
}

void ServoModel::update(micros_t now_us) {
  if (now_us <= last_us_) return;
  micros_t from = last_us_;
  last_us_ = now_us;
  if (pending_) {
    if (now_us < move_from_us_) return;
    target_ = pending_target_;
    pending_ = false;
    from = move_from_us_;
  }
  if (stuck_) return;
  const float speed_dps = 60.0f / (o_.s_per_60deg * slow_factor_);
  const float max_step = speed_dps * static_cast<float>(now_us - from) * 1.0e-6f;
  const float d = target_ - angle_;
  angle_ += d > max_step ? max_step : (d < -max_step ? -max_step : d);
}

HostHal::HostHal(const HostHalOptions& o) : loadcell(o.loadcell), servo(o.servo), opt(o) {}

bool HostHal::servo_feedback_deg(float& deg) {
  if (!opt.servo_feedback) return false;
  servo.update(clock.now_us);
  deg = servo.angle_deg();
  return true;
}

bool HostHal::latch_switch(bool& closed) {
  if (!opt.latch_switch) return false;
  servo.update(clock.now_us);
  closed = servo.angle_deg() >= servo.options().travel_deg - 2.0f;
  return true;
}

bool HostHal::can_send(const gatecan::CanFrame& f) {
  if (can.bus_off || can.from_gate.size() >= can.tx_capacity) return false;
  if (can.tx_mailboxes > 0) {
    const int n = can.tx_mailboxes < 3 ? can.tx_mailboxes : 3;
    int free_mb = -1;
    for (int i = 0; i < n && free_mb < 0; ++i) {
      if (can.mailbox_free_at_us[i] <= clock.now_us) free_mb = i;
    }
    if (free_mb < 0) return false;  // every mailbox still holds a frame the bus has not sent
    const micros_t start = can.bus_free_at_us > clock.now_us ? can.bus_free_at_us : clock.now_us;
    can.bus_free_at_us = start + can.frame_us;
    can.mailbox_free_at_us[free_mb] = can.bus_free_at_us;
  }
  can.from_gate.push_back(f);
  return true;
}

bool HostHal::can_receive(gatecan::CanFrame& f) {
  if (can.to_gate.empty()) return false;
  f = can.to_gate.front();
  can.to_gate.pop_front();
  return true;
}

hal::CanStatus HostHal::can_status() {
  hal::CanStatus s;
  s.bus_off = can.bus_off;
  s.tec = can.bus_off ? 255 : 0;
  s.errors = can.errors;
  return s;
}

bool HostHal::params_load(gatecan::ParamValues& p) {
  if (!flash_has_params) return false;
  p = flash_params;
  return true;
}

bool HostHal::params_store(const gatecan::ParamValues& p) {
  if (flash_fails) return false;
  flash_params = p;
  flash_has_params = true;
  ++flash_writes;
  return true;
}

bool HostHal::driver_fault() {
  const bool f = inject_driver_fault;
  inject_driver_fault = false;
  return f;
}

}  // namespace airdock::gate::host
