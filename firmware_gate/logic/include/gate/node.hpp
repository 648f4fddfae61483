// SPDX-License-Identifier: MIT
// GateNode: one control-loop iteration of the gate between the HAL and the pure logic.
//   iterate(): clock (u32 -> int64 with gatecan::ClockExtender, wrap-safe) -> every received
//   frame through gatecan::Receiver (every rejection counted by class) -> commands, heartbeat,
//   parameters, bench load-cell injection -> load cell, feedback, latch switch, CAN state ->
//   gate::step -> servo pulse (same iteration), backup latch, flash (OPEN only) -> GateEvent
//   frames -> GateStatus + GateTime at 50 Hz, GateCounters round robin at 20 Hz -> watchdog.
// Parameters (gatecan::ParamIndex) map onto gate::Config in config_from_params(); the
// configuration hash ARM must quote is gatecan::config_hash() of the values in force.
// Bench build (NodeOptions::bench_build): load-cell samples come only from BenchLoadCell frames;
// the flight build refuses them (CommandReject event, RejectReason::NotBenchBuild, counted).
// Transmit queue: bxCAN has three mailboxes (RM0090 §32.7.1) and the boot iteration alone sends
// the Boot event, every GateInfo page, GateStatus and GateTime; frames that find no free
// mailbox wait, in order, in a queue of kTxQueue frames that is drained at the start and end of
// every iteration (tx_dropped counts frames that found the queue full, and the queue's frames
// when the controller is bus-off: they would go out stale after the recovery).
// The caller owns the Hal and calls iterate() at 1 kHz; no allocation; not re-entrant.
#pragma once

#include <cstdint>

#include "gate/hal.hpp"
#include "gate/logic.hpp"
#include "gatecan/gatecan.hpp"

namespace airdock::gate {

struct NodeOptions {
  bool bench_build = false;
  std::uint32_t build_id = 0;
  std::uint32_t fw_version = (0u << 16) | (1u << 8) | 0u;  // major.minor.patch
  std::uint32_t reset_cause = 0;                           // gatecan::ResetCause bits
  std::uint32_t boot_count = 0;
  std::uint32_t sysclk_hz = 168'000'000;  // the clock the board runs on (GateInfo page Clock)
  bool clock_fallback = false;            // HSE/PLL failed: running on the HSI
};

// Maps the parameter table onto the logic's configuration (units converted, hash computed).
void config_from_params(const gatecan::ParamValues& p, Config& c);

struct NodeCounters {
  std::uint32_t tx_dropped = 0;
  std::uint32_t loop_overruns = 0;
  std::uint32_t bench_frames_refused = 0;
  std::uint32_t commands_queued_dropped = 0;
  std::uint32_t flash_errors = 0;
};

class GateNode {
 public:
  static constexpr std::uint32_t kStatusPeriodUs = 20'000;    // 50 Hz
  static constexpr std::uint32_t kCountersPeriodUs = 50'000;  // 20 Hz
  static constexpr std::uint32_t kLoopPeriodUs = 1'000;
  static constexpr int kMaxRxPerIteration = 8;
  static constexpr std::uint8_t kTxQueue = 16;

  GateNode(hal::Hal& hal, const NodeOptions& opt);
  // One control-loop iteration (see the file comment).
  void iterate();

  [[nodiscard]] const GateState& state() const { return s_; }
  [[nodiscard]] const Config& config() const { return cfg_; }
  [[nodiscard]] const gatecan::ParamValues& params() const { return params_; }
  [[nodiscard]] const gatecan::RxCounters& rx_counters() const { return rx_.counters(); }
  [[nodiscard]] const NodeCounters& counters() const { return counters_; }
  [[nodiscard]] micros_t now_us() const { return now_us_; }
  [[nodiscard]] std::uint16_t servo_pulse_us() const { return s_.servo_pulse_us; }

 private:
  void receive_frames(Inputs& in);
  void handle_command(const gatecan::GateCommand& c);
  void handle_param_set(const gatecan::ParamSet& m);
  void handle_param_get(const gatecan::ParamGet& m);
  void send_events(const Outputs& o);
  void send_event(gatecan::Event e, std::uint8_t detail, std::uint32_t value);
  void send_info_pages();
  void send_periodic();
  void send(const gatecan::CanFrame& f);
  void flush_tx();
  template <typename M>
  void send_msg(const M& m) {
    send(tx_.make(m));
  }
  void apply_params();

  hal::Hal& hal_;
  NodeOptions opt_;
  gatecan::ParamValues params_{};
  Config cfg_{};
  GateState s_{};
  gatecan::Receiver rx_{gatecan::Direction::OnboardToGate};
  gatecan::Sender tx_{};
  gatecan::ClockExtender clock_{};
  micros_t now_us_ = 0;
  std::uint32_t now32_ = 0;
  bool booted_ = false;
  bool latch_written_ = false;
  bool latch_value_ = false;
  bool resumed_closed_ = false;
  // Commands waiting for the logic (one is handed over per iteration).
  Command queue_[4]{};
  std::uint8_t q_head_ = 0, q_count_ = 0;
  std::uint32_t current_arg_ = 0;  // wire arg of the command handed over this iteration
  bool bench_sample_ = false;
  std::int32_t bench_counts_ = 0;
  bool heartbeat_ = false;
  std::uint8_t phase_ = 0;
  bool send_info_ = false;
  micros_t next_status_us_ = 0;
  micros_t next_counters_us_ = 0;
  std::uint8_t counter_index_ = 0;
  std::uint16_t loop_max_us_ = 0;
  std::uint32_t last_bus_errors_ = 0;
  bool bus_off_pending_ = false;
  std::uint32_t bus_off_t32_ = 0;
  NodeCounters counters_{};
  gatecan::CanFrame txq_[kTxQueue]{};
  std::uint8_t txq_head_ = 0, txq_count_ = 0;
};

}  // namespace airdock::gate
