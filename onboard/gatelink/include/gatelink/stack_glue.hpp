// SPDX-License-Identifier: MIT
// StackGlue: the flight stack's side of the gate, between the raw CAN frames (from a gatelink
// Transport: SocketCAN or UDP, or the bench's simulated CAN ports) and the flight core; one piece
// for dock_onboard (app::GateGlue) and the bench's gate loop. Pure (no I/O, no clock): frames in
// with their receive time, frames out from step(), so dock_replay reproduces it from the logged
// frames. Inputs: on_frame(frame, rx_us) for every received data frame. step(now_us, stack) (before
// the stack's step): hands the link's status and events to the stack
//   as core::GateInput (self_test_ok once the gate left SELF_TEST for OPEN/ARMED/CLOSING/CLOSED,
//   config_hash_ok from the gate's GateInfo page against the expected parameters).
// command(now_us, cmd, phase) (after the stack's step): our heartbeat phase, and the stack's gate
//   request passed on at most every 200 ms while it repeats.
// Preflight configuration (tolerates lost frames: 20 % both ways is tested): while the gate is
//   OPEN, set ServoFeedbackFitted / LatchSwitchFitted to the configured hardware (each ParamSet
//   retried by the link), read both back with ParamGet (a mismatch writes again), then
//   RequestInfo, repeated every info_retry_us until the gate's configuration-hash page arrives.
//   Gives up (config_failed, the preflight then sees a hash mismatch) after kMaxConfigFailures
//   failed requests.
// Gate status from repeated frames: GateInput::latch_frames / hanging_frames / empty_frames count
//   the consecutive accepted GateStatus frames that were CLOSED with the latch switch closed /
//   the hanging-load flag / the closed-empty flag (a lost frame neither counts nor breaks a run;
//   a frame without the flag restarts it), so the mission never acts on one frame.
// poll(now_us, out): frames due now (heartbeat 10 Hz, commands, parameter requests).
#pragma once

#include <cstdint>
#include <vector>

#include "airdock/core/docking_stack.hpp"
#include "airdock/core/gate_wire.hpp"
#include "gatelink/link.hpp"

namespace airdock::gatelink {

struct GateHardware {
  bool servo_feedback_fitted = true;
  bool latch_switch_fitted = true;
};

class StackGlue {
 public:
  explicit StackGlue(const GateHardware& hw) : hw_(hw) {}
  void on_frame(const gatecan::CanFrame& f, micros_t rx_us);
  void step(micros_t now_us, core::DockingStack& stack);
  void command(micros_t now_us, core::GateCommand c, core::MissionPhase phase,
               bool terminal_rise = false);
  void poll(micros_t now_us, std::vector<gatecan::CanFrame>& out);

  core::GateState state() const { return state_; }
  bool self_test_ok() const { return self_test_ok_; }
  bool hash_ok() const { return hash_ok_; }
  bool configured() const { return config_step_ == kConfigDone; }
  bool config_failed() const { return config_step_ < 0; }
  // The gate's own contact-detected -> CLOSED time from its last CLOSED event (s), -1 before one.
  double closed_latency_s() const { return closed_latency_s_; }
  const GateLink& link() const { return link_; }
  // What the last step() handed to the stack.
  const core::GateInput& last_input() const { return last_in_; }

  static constexpr int kConfigDone = 5;
  static constexpr int kMaxConfigFailures = 20;
  static constexpr micros_t kInfoRetryUs = 300'000;

 private:
  void configure(micros_t now_us);
  void count_status();

  GateHardware hw_;
  GateLink link_;
  core::GateState state_ = core::GateState::kUnknown;
  core::GateCommand last_cmd_ = core::GateCommand::kNone;
  micros_t last_cmd_us_ = INT64_MIN;
  std::uint8_t events_ = 0;
  bool news_ = false;
  bool self_test_ok_ = false;
  bool hash_ok_ = false;
  // 0/1: set servo feedback / latch switch, 2/3: read them back, 4: the hash page, 5: done;
  // -1: failed.
  int config_step_ = 0;
  int config_failures_ = 0;
  micros_t info_sent_us_ = INT64_MIN;
  bool issued_ = false;  // a parameter request of the configuration is in the link
  std::uint32_t status_seen_ = 0;
  int latch_frames_ = 0, hanging_frames_ = 0, empty_frames_ = 0;
  core::GateInput last_in_{};
  double closed_latency_s_ = -1.0;
};

}  // namespace airdock::gatelink
