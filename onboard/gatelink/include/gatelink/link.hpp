// SPDX-License-Identifier: MIT
// GateLink: the onboard side's protocol state for the gate (pure: no I/O, no clock reads; every
// call takes the time, CLOCK_MONOTONIC microseconds, airdock::micros_t). node.hpp drives it from a
// Transport.
//
// Inputs: received items (on_rx: frames with their kernel receive time, bus reports).
// Outputs: frames due now (poll): the OnboardHeartbeat every heartbeat_period_us (10 Hz), queued
//   commands, parameter requests and their retries.
// What it does with every frame: common's Receiver judges it (CRC, DLC, version, ID and
//   direction, alive counter) and counts each rejection; only accepted frames change the view.
//   GateStatus -> status(); GateTime -> the clock offset estimator (gate us clock, wraps at 2^32)
//   so gate timestamps (CONTACT, LATCH) are placed on the onboard time line; GateCounters -> the
//   gate's own counters (remote_counter); GateInfo -> versions, boot count, the gate's
//   configuration hash (compared with the expected one: config_hash_ok()); GateEvent -> events().
// Parameters: one request in flight; retried every param_retry_us up to param_retries times;
//   the ParamAck must match the index and the low nibble of the sequence. A confirmed value (set
//   or read back) updates the expected configuration, whose CRC-32 ARM quotes (params.hpp).
// Requests (GateCommand, ParamSet) carry the freshness value of the gate clock (docs/protocol.md):
//   the last GateTime's gate_time_us plus the onboard time since; none is sent before the first
//   GateTime (or after the gate rebooted, until its next one), and a burst waits while it would
//   lead the gate clock by more than gatecan::kFreshnessMaxLead ticks.
// Silence: no accepted frame from the gate for silence_timeout_us (default: the heartbeat timeout
//   parameter, 500 ms) makes gate_silent() true and queues a SilenceStarted event; the next
//   accepted frame ends it.
// Bus reports: error frames and bus-off are counted and queued as events.
// Errors: request_* return LinkError (Busy while a parameter request is in flight, UnknownParam,
//   OutOfRange before anything is sent). Nothing throws.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>

#include "airdock/expected.hpp"
#include "airdock/time.hpp"
#include "gatecan/gatecan.hpp"
#include "gatelink/transport.hpp"

namespace airdock::gatelink {

struct LinkConfig {
  micros_t heartbeat_period_us = 100'000;  // OnboardHeartbeat at 10 Hz (DESIGN.md §4)
  micros_t silence_timeout_us = 500'000;   // = default heartbeat_timeout_ms parameter
  micros_t param_retry_us = 100'000;       // resend an unanswered ParamSet/ParamGet after this
  int param_retries = 3;                   // resends before the request fails with Timeout
  bool send_heartbeat = true;              // false: a listen-only tool on a live vehicle bus
  gatecan::ParamValues expected_params = gatecan::default_params();  // what ARM quotes
};

enum class LinkError : std::uint8_t {
  Busy = 1,          // a parameter request is already in flight
  UnknownParam = 2,  // index not in common's parameter table
  OutOfRange = 3,    // value outside the table's [min, max] (not sent)
  Timeout = 4,       // no ParamAck after all retries
  Rejected = 5,      // the gate answered with a ParamStatus other than Ok
  NoAnswer = 6,      // nothing known yet (e.g. the gate's hash before its GateInfo page)
};
const char* to_string(LinkError e);

struct LinkEvent {
  enum class Kind : std::uint8_t {
    Gate,            // a GateEvent frame (gate_event), with local_time_us where it has a gate time
    SilenceStarted,  // no accepted gate frame for silence_timeout_us
    SilenceEnded,
    BusError,  // error frame from the CAN controller (error_class)
    BusOff,
    BusRestarted,
    GateRebooted,  // Event::Boot seen: counters and the clock estimate restart
  };
  Kind kind = Kind::Gate;
  micros_t rx_time_us = 0;  // when it arrived / was detected (onboard clock)
  gatecan::GateEvent gate_event{};
  bool has_local_time = false;  // Contact, LatchConfirmed, Fault, Released: the gate stamp mapped
  micros_t local_time_us = 0;   // onto the onboard clock via the offset estimator
  std::uint32_t error_class = 0;
};

struct ParamResult {
  enum class State : std::uint8_t { Idle, Pending, Done, Failed };
  State state = State::Idle;
  std::uint8_t index = 0;
  std::int32_t value = 0;  // value now in force at the gate (Done, or Failed with Rejected)
  gatecan::ParamStatus status = gatecan::ParamStatus::Ok;
  LinkError error = LinkError::Timeout;  // when Failed
};

struct CommandResult {
  enum class State : std::uint8_t { None, Pending, Acked, Rejected };
  State state = State::None;
  gatecan::Command command = gatecan::Command::Arm;
  gatecan::RejectReason reason = gatecan::RejectReason::WrongState;
};

struct LinkCounters {
  std::uint32_t bus_errors = 0;
  std::uint32_t bus_off = 0;
  std::uint32_t other_direction = 0;  // our own direction's frames from other senders (not bad)
  std::uint32_t tx_frames = 0;
  std::uint32_t param_resends = 0;
  std::uint32_t param_timeouts = 0;
  std::uint32_t silences = 0;
  std::uint32_t gate_reboots = 0;
};

class GateLink {
 public:
  explicit GateLink(const LinkConfig& cfg = LinkConfig{});

  // ---- inputs
  void on_rx(const RxItem& item);
  void set_phase(gatecan::MissionPhase phase, std::uint8_t flags = 0);
  // Stops / restarts the heartbeat (a listen-only tool; tests of the gate's heartbeat timeout).
  void set_heartbeat_enabled(bool on) { cfg_.send_heartbeat = on; }
  // Frames to send now (heartbeat, commands, parameter requests). Returns the count written.
  std::size_t poll(micros_t now_us, gatecan::CanFrame* out, std::size_t cap);
  // Time of the next poll() that may produce a frame or detect silence.
  micros_t next_deadline_us() const;

  // ---- requests (go out at the next poll)
  void command(gatecan::Command c, std::uint32_t arg, micros_t now_us);
  void arm(micros_t now_us) { command(gatecan::Command::Arm, expected_hash(), now_us); }
  // Release needs the confirmation code derived from the configuration hash, and the gate accepts
  // it only while our heartbeat says MissionPhase::Ground (set_phase first).
  void release(micros_t now_us) {
    command(gatecan::Command::Release, gatecan::release_code(expected_hash()), now_us);
  }
  Expected<void, LinkError> request_param_get(std::uint8_t index, micros_t now_us);
  Expected<void, LinkError> request_param_set(std::uint8_t index, std::int32_t value,
                                              micros_t now_us);
  const ParamResult& param_result() const { return param_; }
  const CommandResult& command_result() const { return cmd_; }

  // ---- view
  bool have_status() const { return have_status_; }
  const gatecan::GateStatus& status() const { return status_; }
  micros_t status_rx_us() const { return status_rx_us_; }
  std::uint32_t status_count() const { return status_count_; }  // GateStatus frames accepted
  bool gate_silent() const { return silent_; }
  bool ever_heard() const { return ever_heard_; }
  const gatecan::ClockOffsetEstimator& clock() const { return clock_; }
  const gatecan::RxCounters& rx_counters() const { return rx_.counters(); }
  const LinkCounters& counters() const { return counters_; }
  // The gate's counters as last reported (GateCounters frames, round robin).
  bool remote_counter(gatecan::CounterIndex i, std::uint32_t& value) const;
  bool info(gatecan::InfoPage page, std::uint32_t& value, std::uint8_t& extra) const;
  std::uint32_t expected_hash() const { return expected_hash_; }
  void set_expected_params(const gatecan::ParamValues& p);
  // True / false once the gate reported its hash (GateInfo ConfigHash); NoAnswer before.
  Expected<bool, LinkError> config_hash_ok() const;
  bool pop_event(LinkEvent& out);
  // The gate clock now, extrapolated from the last GateTime (what requests are stamped with);
  // meaningful once gate_clock_known().
  bool gate_clock_known() const { return have_gate_time_; }
  std::uint32_t gate_time_now(micros_t now_us) const;

 private:
  void on_frame(const gatecan::CanFrame& f, micros_t rx_us);
  void push(const LinkEvent& e);
  void send_param_request(gatecan::CanFrame* out, std::size_t& n, std::size_t cap, micros_t now_us);
  bool request_ready(gatecan::MsgId id, micros_t now_us) const;

  LinkConfig cfg_;
  gatecan::Receiver rx_{gatecan::Direction::GateToOnboard};
  gatecan::Sender tx_;
  gatecan::ClockOffsetEstimator clock_;
  std::uint32_t expected_hash_ = 0;

  gatecan::MissionPhase phase_ = gatecan::MissionPhase::Preflight;
  std::uint8_t phase_flags_ = 0;
  bool heartbeat_now_ = false;  // flags changed: send a heartbeat at the next poll
  micros_t next_heartbeat_us_ = 0;
  bool started_ = false;
  micros_t start_us_ = 0;
  micros_t last_poll_us_ = 0;

  // The gate clock as last reported (GateTime), for the freshness of our requests.
  bool have_gate_time_ = false;
  std::uint32_t gate_time_us_ = 0;
  micros_t gate_time_rx_us_ = 0;

  bool have_status_ = false;
  gatecan::GateStatus status_{};
  micros_t status_rx_us_ = 0;
  std::uint32_t status_count_ = 0;
  micros_t last_heard_us_ = 0;
  bool ever_heard_ = false;
  bool silent_ = false;

  std::uint32_t remote_[static_cast<std::size_t>(gatecan::CounterIndex::Count)] = {};
  bool remote_seen_[static_cast<std::size_t>(gatecan::CounterIndex::Count)] = {};
  std::uint32_t info_value_[static_cast<std::size_t>(gatecan::InfoPage::Count)] = {};
  std::uint8_t info_extra_[static_cast<std::size_t>(gatecan::InfoPage::Count)] = {};
  bool info_seen_[static_cast<std::size_t>(gatecan::InfoPage::Count)] = {};

  // Parameter request in flight.
  ParamResult param_{};
  bool param_is_set_ = false;
  std::int32_t param_set_value_ = 0;
  std::uint8_t param_seq_ = 0;     // ParamGet sequence
  std::uint8_t param_nibble_ = 0;  // what the ParamAck must echo for the last request sent
  int param_sends_ = 0;
  micros_t param_next_us_ = 0;
  bool param_send_now_ = false;

  // Queued commands (sent in order at the next poll).
  std::deque<gatecan::GateCommand> cmd_queue_;
  CommandResult cmd_{};

  LinkCounters counters_{};
  std::deque<LinkEvent> events_;
};

}  // namespace airdock::gatelink
