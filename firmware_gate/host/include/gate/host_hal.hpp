// SPDX-License-Identifier: MIT
// The gate's host HAL: simulated parts behind gate::hal::Hal, for host tests, the bench and the
// gate emulator (firmware_gate/emulator/). Deterministic (seeded noise), time passed in.
//   SimClock        int64 us; the HAL reports its low 32 bits, so a start near 2^32 tests wrap
//   LoadCellSource  force (N) -> counts: HX711 at 80 or 10 Hz (24-bit) or the fast ADC at 1 kHz
//                   (12-bit, instrumentation amp); adds propeller vibration and noise; can be
//                   disconnected, stuck, or fed explicit samples (feed_counts). The HX711's
//                   output settling (its digital filter) is the world's gauge model
//                   (hil_tests/world hx711.hpp), applied to the force before set_force_n()
//   ServoModel      PWM period (new pulse from the next period start), dead time, speed in
//                   s/60 deg, travel; angle from the pulse by linear interpolation open..closed
//   CanPort         frames to the gate (rx) and from it (tx), a TX capacity, bus-off injection,
//                   optionally bxCAN's three transmit mailboxes draining at 1 Mbit/s
//   HostHal         all of the above + backup registers and a parameter "flash" that survive
//                   a simulated watchdog reset (they live outside the node)
#pragma once

#include <cstdint>
#include <deque>

#include "airdock/time.hpp"
#include "gate/hal.hpp"

namespace airdock::gate::host {

struct SimClock {
  micros_t now_us = 0;
  [[nodiscard]] std::uint32_t now32() const { return static_cast<std::uint32_t>(now_us); }
};

enum class LoadCellKind : std::uint8_t { kHx711_80Hz, kHx711_10Hz, kFastAdc1kHz };

struct LoadCellOptions {
  LoadCellKind kind = LoadCellKind::kHx711_80Hz;
  float counts_per_newton = 1.0e5f;  // HX711 + 1 kg cell at gain 128: ~1e5 counts/N (1e-5 N/count)
  std::int32_t zero_counts = 12'000;
  float vibration_n = 0.0f;     // propeller vibration amplitude
  float vibration_hz = 150.0f;  // blade-pass frequency
  float noise_n = 0.002f;       // uniform force noise amplitude (vibration-free pickup)
  // The converter's own noise, always present (HX711 at gain 128: tens of counts; a 12-bit ADC:
  // about one LSB), so a noiseless force still never gives identical raw samples for long,
  // which the gate would rightly call a stuck sensor.
  std::int32_t intrinsic_noise_counts = -1;  // -1: 30 for the HX711, 1 for the fast ADC
  std::uint32_t seed = 1;
};

class LoadCellSource {
 public:
  explicit LoadCellSource(const LoadCellOptions& o = {});
  void set_force_n(float f) { force_n_ = f; }
  [[nodiscard]] float force_n() const { return force_n_; }
  void set_connected(bool c) { connected_ = c; }
  void set_stuck(bool s) { stuck_ = s; }
  // Explicit samples: the next conversions return these (in order) instead of the force model.
  void feed_counts(std::int32_t counts) { fed_.push_back(counts); }
  // A new conversion at `now_us`, if one is due.
  bool read(micros_t now_us, std::int32_t& counts);
  [[nodiscard]] micros_t period_us() const;
  [[nodiscard]] const LoadCellOptions& options() const { return o_; }

 private:
  LoadCellOptions o_;
  float force_n_ = 0.0f;
  bool connected_ = true;
  bool stuck_ = false;
  micros_t next_us_ = 0;
  std::int32_t last_ = 0;
  std::uint32_t rng_;
  std::deque<std::int32_t> fed_;
};

struct ServoOptions {
  std::uint16_t period_us = 20'000;  // 50 Hz analog; 3'003 for a 333 Hz digital servo
  std::uint32_t dead_time_us = 2'000;
  float s_per_60deg = 0.08f;
  float travel_deg = 60.0f;
  std::uint16_t open_us = 1'000;    // pulse of 0 deg
  std::uint16_t closed_us = 2'000;  // pulse of travel_deg
};

class ServoModel {
 public:
  explicit ServoModel(const ServoOptions& o = {}) : o_(o) {}
  void command(std::uint16_t pulse_us, micros_t now_us);
  void update(micros_t now_us);
  [[nodiscard]] float angle_deg() const { return angle_; }
  [[nodiscard]] std::uint16_t pulse_us() const { return pulse_; }
  [[nodiscard]] const ServoOptions& options() const { return o_; }
  // Bench fault injection: a stuck servo does not move; a slow one moves `slow_factor` times
  // slower than its rating (brown-out, binding linkage).
  void set_fault(bool stuck, float slow_factor) {
    stuck_ = stuck;
    slow_factor_ = slow_factor < 1.0f ? 1.0f : slow_factor;
  }

 private:
  ServoOptions o_;
  bool stuck_ = false;
  float slow_factor_ = 1.0f;
  std::uint16_t pulse_ = 0;
  float angle_ = 0.0f;
  float target_ = 0.0f;
  float pending_target_ = 0.0f;
  micros_t move_from_us_ = 0;  // first PWM edge with the new pulse + dead time
  bool pending_ = false;
  micros_t last_us_ = 0;
};

struct CanPort {
  std::deque<gatecan::CanFrame> to_gate;
  std::deque<gatecan::CanFrame> from_gate;
  std::size_t tx_capacity = 1024;  // frames the "bus" takes before the gate sees busy mailboxes
  // bxCAN has three transmit mailboxes (RM0090 §32.7.1); 0 = unlimited (the default, as the
  // bench has always run), 3 = the chip: a mailbox is busy until the bus has sent its frame,
  // frames go out one after another, each frame_us long (8 data bytes at 1 Mbit/s: 111 bits +
  // up to 24 stuff bits + 3 of interframe space ~ 138 us).
  int tx_mailboxes = 0;
  micros_t frame_us = 138;
  micros_t mailbox_free_at_us[3] = {0, 0, 0};
  micros_t bus_free_at_us = 0;
  bool bus_off = false;
  std::uint32_t errors = 0;
};

struct HostHalOptions {
  LoadCellOptions loadcell{};
  ServoOptions servo{};
  bool servo_feedback = false;
  bool latch_switch = false;
};

class HostHal final : public hal::Hal {
 public:
  explicit HostHal(const HostHalOptions& o = {});
  std::uint32_t now_us32() override { return clock.now32(); }
  bool loadcell_read(std::int32_t& counts) override { return loadcell.read(clock.now_us, counts); }
  void servo_set_pulse_us(std::uint16_t us) override { servo.command(us, clock.now_us); }
  bool servo_feedback_deg(float& deg) override;
  bool latch_switch(bool& closed) override;
  bool can_send(const gatecan::CanFrame& f) override;
  bool can_receive(gatecan::CanFrame& f) override;
  hal::CanStatus can_status() override;
  void watchdog_kick() override { ++watchdog_kicks; }
  bool backup_latched_closed() override { return backup_latched; }
  void backup_set_latched_closed(bool c) override { backup_latched = c; }
  bool params_load(gatecan::ParamValues& p) override;
  bool params_store(const gatecan::ParamValues& p) override;
  bool driver_fault() override;

  SimClock clock{};
  LoadCellSource loadcell;
  ServoModel servo;
  CanPort can{};
  HostHalOptions opt;
  bool backup_latched = false;
  bool flash_has_params = false;
  gatecan::ParamValues flash_params{};
  bool flash_fails = false;  // inject a flash erase/program error
  int flash_writes = 0;
  bool inject_driver_fault = false;
  std::uint64_t watchdog_kicks = 0;
};

}  // namespace airdock::gate::host
