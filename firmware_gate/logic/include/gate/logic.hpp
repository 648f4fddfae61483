// SPDX-License-Identifier: MIT
// The gate's decision logic as one pure step function (DESIGN §5, issue 4):
//   step(config, state, inputs) -> outputs, with state updated in place.
// "Pure": no clock reads, no globals, no I/O; time comes in as inputs.now_us (airdock::micros_t,
// already extended from the MCU's 32-bit timer by the caller). The caller (gate/node.hpp) turns
// CAN frames into Inputs::command / heartbeat and Outputs into frames, servo pulses, backup
// register and flash writes. The same source builds for the host and the Cortex-M4.
//
// States: BOOT -> SELF_TEST -> OPEN -> ARMED -> CLOSING -> CLOSED (latched), and FAULT.
//  - BOOT: if the backup-register latch says CLOSED (inputs.boot_latched_closed) the gate resumes
//    CLOSED with the closed pulse in the very first step; otherwise it starts SELF_TEST.
//  - SELF_TEST: counts load-cell samples over self_test_window_us; fewer than min_sample_rate_hz
//    (a 10 Hz HX711) is kTooSlow, none is kDisconnected; with servo feedback fitted, the feedback
//    must read the open position. Passes to OPEN, fails to FAULT.
//  - OPEN: ARM quotes the configuration hash and tares (mean of the last kTareSamples samples);
//    refused on a hash mismatch, an active sensor fault or too few samples. Calibrate (known
//    mass) and parameter writes happen only here (Outputs::store_calibration, config_writable()).
//  - ARMED: force = scale * (counts - tare); ForceFilter; contact when the filtered force is >=
//    threshold for debounce_samples consecutive samples. The servo is commanded closed in the
//    same step and a CONTACT event carries the gate timestamp.
//    Terminal rise: while the last heartbeat (at most terminal_hold_us old) carries
//    HeartbeatFlag::TerminalRise, the follower climbs straight into the bar at constant velocity,
//    so the gauge sees no manoeuvre load: the filter's baseline is held at its value from the
//    start of the rise, and a second path declares contact when the filtered force is >=
//    terminal_threshold_n for terminal_debounce_samples samples (a median of three above it
//    means two raw samples agree); that threshold adapts to the vibration measured while ARMED
//    (Config::terminal_vib_factor). It catches a slow, growing push (the baseline cannot follow
//    it) and a light touch (a 1-2 N bounce of the light bar). The terminal mode ends with the
//    flag, with the heartbeat's freshness, or on leaving ARMED; the normal path runs throughout.
//  - CLOSING: CLOSED after the travel time (travel_time_us plus one PWM period, the time the
//    new pulse width needs to take effect), or earlier when servo feedback reads the closed
//    position; feedback that has not arrived by twice the travel time + 50 ms is kServoPosition
//    (FAULT, servo stays closed).
//  - CLOSED: latched (Outputs::latch_closed is written to backup registers by the caller). Only a
//    release command with the right confirmation code, while a fresh heartbeat reports a mission
//    phase in release_phase_mask, opens it; or REOPEN_EMPTY (the configuration hash) while the
//    gate is closed empty (below). Heartbeat loss, bad frames, sensor faults never do.
//    Bar or nothing (docs/gate.md "Closed: the bar or nothing"): the tared median force (the
//    gauge against its ARM tare, no baseline) tells them apart. Hanging: <= -hang_threshold_n
//    for hang_debounce_samples samples (the bar holds the gate up against the follower's
//    weight). Load sensed: |force| >= load_threshold_n (a bar on the floor, a rim or hanging).
//    Closed empty: CLOSED for empty_quiet_us, fresh samples, no sensor fault and no load sensed
//    in the last empty_quiet_us. REOPEN_EMPTY is refused (RejectReason::kLoadSensed) unless the
//    gate is closed empty now, so a closed gate with the bar in it is never opened by it.
//  - FAULT: servo holds its last command (closed stays closed). SELF_TEST re-runs from FAULT.
// Heartbeat-loss disarm: ARMED without a heartbeat for heartbeat_disarm_us goes back to OPEN
// (after a companion crash the vehicle lands with an armed gate: a pinch on the ground); never
// while the terminal mode is on (which ends terminal_hold_us after the last heartbeat that
// carried the flag). It never moves a closed servo.
// Faults are bit flags (Fault); heartbeat loss and CAN bus-off are reported flags that never
// change the state or move the servo. Every command gets exactly one ACK or REJECT event.
// Cost: O(1), no allocation; at most kMaxEvents events per step.
#pragma once

#include <cstdint>

#include "airdock/time.hpp"
#include "gate/force_filter.hpp"
#include "gate/param_map.hpp"

namespace airdock::gate {

enum class State : std::uint8_t {
  kBoot,
  kSelfTest,
  kOpen,
  kArmed,
  kClosing,
  kClosed,
  kFault,
  kCount
};
const char* to_string(State s);

// Fault and warning flags (a bit set; reported in status frames).
namespace fault {
constexpr std::uint16_t kLoadCellStuck = 1u << 0;
constexpr std::uint16_t kLoadCellDisconnected = 1u << 1;  // no sample within disconnect timeout
constexpr std::uint16_t kLoadCellSaturated = 1u << 2;
constexpr std::uint16_t kLoadCellTooSlow = 1u << 3;  // data-ready rate below min_sample_rate_hz
constexpr std::uint16_t kServoPosition = 1u << 4;    // feedback never reached the commanded end
constexpr std::uint16_t kCanBusOff = 1u << 5;        // warning: bxCAN went bus-off (recovering)
constexpr std::uint16_t kFlash = 1u << 6;            // calibration sector erase/write failed
constexpr std::uint16_t kConfigInvalid = 1u << 7;    // flash copy of the parameters rejected
// Bits 0..7 are gatecan::FaultBit on the wire; the two below are reported otherwise.
constexpr std::uint16_t kHeartbeatLost = 1u << 8;  // warning: onboard heartbeat timed out
constexpr std::uint16_t kDriver = 1u << 9;         // a driver poll timed out (see counters)
constexpr std::uint16_t kSensorMask =
    kLoadCellStuck | kLoadCellDisconnected | kLoadCellSaturated | kLoadCellTooSlow;
constexpr std::uint16_t kStateChanging = kSensorMask | kServoPosition;
}  // namespace fault

enum class CommandType : std::uint8_t {
  kNone,
  kArm,  // arg_u32: configuration hash quoted by the onboard side
  kDisarm,
  kTare,
  kManualClose,
  kRelease,  // arg_u32: confirmation code
  kSelfTest,
  kCalibrate,    // arg_u32: known mass in milligrams
  kClearFault,   // FAULT (servo open) -> SELF_TEST
  kReopenEmpty,  // arg_u32: configuration hash; CLOSED and closed empty -> OPEN (servo open)
  kCount
};

enum class RejectReason : std::uint8_t {
  kNone,
  kWrongState,
  kHashMismatch,
  kSensorFault,
  kNotEnoughSamples,
  kBadConfirmation,
  kPhaseNotAllowed,  // heartbeat missing or phase not in release_phase_mask
  kBadArgument,
  kLoadSensed,  // REOPEN_EMPTY while the gauge senses (or cannot rule out) a load
  kCount
};

struct Command {
  CommandType type = CommandType::kNone;
  std::uint32_t arg_u32 = 0;
};

// Defaults: the values that fly with the default parameters (gatecan/params.hpp, the one
// table), through the same conversions as config_from_params (gate/param_map.hpp); the fields
// that are not parameters are the logic's own constants.
namespace detail {
using gatecan::ParamIndex;
constexpr std::int32_t p(ParamIndex i) {
  return gatecan::param_default(i);
}
}  // namespace detail

struct Config {
  // Calibration (stored in flash): force_n = scale_n_per_count * (counts - tare_counts).
  float scale_n_per_count =
      param_map::scale_n_per_count(detail::p(detail::ParamIndex::CalScale_nN_per_count));
  std::int32_t offset_counts = detail::p(detail::ParamIndex::CalOffset_counts);
  float threshold_n = param_map::kDefaultThresholdN;
  // Consecutive samples >= threshold.
  std::uint8_t debounce_samples =
      static_cast<std::uint8_t>(detail::p(detail::ParamIndex::DebounceSamples));
  ForceFilterConfig filter{};
  // Terminal-rise path (see ARMED above): at most half the normal threshold (1.5 N); the light
  // bar's bounces on the floor reach 1.4-5 N (bench), the stalled push grows by ~4.5 N/s.
  float terminal_threshold_n = param_map::terminal_threshold_max_n(param_map::kDefaultThresholdN);
  std::uint8_t terminal_debounce_samples = 1;
  // The terminal threshold comes down to terminal_vib_factor x the peak-to-peak envelope of
  // the (median-filtered, tared) force the gate has seen while ARMED (envelope relaxing with
  // vib_decay_s, set to the full threshold at tare, frozen in the rise), never below
  // terminal_threshold_min_n. The held baseline lies inside that envelope, so in the rise
  // vibration and loads of the same size stay below 1/factor of the threshold. A quiet
  // airframe (the bench's world: ~0.3 N peak-to-peak after the median) gets the 0.75 N floor, a
  // rough one (0.6 N vibration, manoeuvre loads) keeps 1.5 N.
  float terminal_threshold_min_n =
      param_map::terminal_threshold_min_n(param_map::kDefaultThresholdN);
  float terminal_vib_factor = 1.5f;
  float vib_decay_s = 2.0f;
  // The flag counts only this long after the heartbeat that carried it (10 Hz heartbeat: two
  // periods and some bus delay); a lost "rise over" heartbeat cannot keep the gate sensitive.
  std::uint32_t terminal_hold_us = 250'000;
  // Closed: the bar or nothing (see CLOSED above; docs/gate.md). The follower's weight is
  // ~16 N; the onboard hang check pulls >= 15 % of it (>= 2.3 N) onto a bar in the gate, so a
  // hanging bar reads <= -2.3 N; the closed, empty gate in hover reads the airframe's vibration
  // after the median (bench 0.2-0.4 N peak-to-peak, rough airframes 0.6 N: the terminal
  // threshold's envelope figures) and the arm's own inertia (30 g x a few m/s^2 < 0.2 N).
  // 1.0 N sits above both and below the hang check's pull; 4 samples (50 ms at 80 Hz) against
  // single vibration peaks past the median.
  float hang_threshold_n = 1.0f;
  std::uint8_t hang_debounce_samples = 4;
  float load_threshold_n = 1.0f;
  // Quiet this long (and CLOSED this long) = closed empty: longer than a bar needs to cross the
  // 40 mm of free travel in the closed channel at the hang check's pull (~0.1 s), so a bar moving
  // from the floor to the arm is not taken for nothing; 24 samples at 80 Hz.
  std::uint32_t empty_quiet_us = 300'000;
  // ARMED without a heartbeat this long -> OPEN (see above): 6 x the heartbeat timeout; past
  // PX4's offboard-loss timeout (COM_OF_LOSS_T, 1 s default) and its failsafe action, so the
  // vehicle is no longer flying the mission by then.
  std::uint32_t heartbeat_disarm_us = 3'000'000;
  std::uint16_t servo_open_us =
      static_cast<std::uint16_t>(detail::p(detail::ParamIndex::ServoOpenPulse_us));
  std::uint16_t servo_closed_us =
      static_cast<std::uint16_t>(detail::p(detail::ParamIndex::ServoClosedPulse_us));
  // 20000 (50 Hz analog) or 3003 (333 Hz digital).
  std::uint16_t servo_period_us =
      param_map::servo_period_us(detail::p(detail::ParamIndex::ServoRate_Hz));
  float travel_deg = param_map::travel_deg(detail::p(detail::ParamIndex::TravelAngle_cdeg));
  // 60 deg at 0.08 s/60 deg (no feedback fitted).
  std::uint32_t travel_time_us =
      static_cast<std::uint32_t>(detail::p(detail::ParamIndex::TravelTime_us));
  float feedback_tolerance_deg = 5.0f;
  std::uint32_t heartbeat_timeout_us =
      static_cast<std::uint32_t>(detail::p(detail::ParamIndex::HeartbeatTimeout_ms)) * 1000u;
  std::uint32_t release_code = 0x5AFE;   // a release must carry it (the node sets
                                         // gatecan::release_code(config_hash))
  std::uint32_t release_phase_mask = 0;  // bit p set: mission phase p allows release
  // Sensor supervision.
  // 10 Hz HX711 fails, 80 Hz passes.
  float min_sample_rate_hz = static_cast<float>(detail::p(detail::ParamIndex::MinSampleRate_Hz));
  std::uint32_t self_test_window_us = 250'000;
  std::uint32_t disconnect_timeout_us = 200'000;
  std::uint32_t stuck_time_us = 500'000;  // identical raw counts for this long = stuck
  std::int32_t counts_min = -0x800000;    // HX711 24-bit two's complement rails
  std::int32_t counts_max = 0x7FFFFF;
  std::uint32_t config_hash = 0;  // CRC-32 of the parameter table, computed by the caller
};

[[nodiscard]] micros_t travel_time_us(const Config& c);

constexpr std::uint8_t kTareSamples = 16;
// Inputs::heartbeat_flags bit of the terminal rise (= gatecan::HeartbeatFlag::TerminalRise; the
// logic does not depend on the wire header, node.cpp checks the two agree).
constexpr std::uint8_t kHeartbeatTerminalRise = 1u << 2;

struct Inputs {
  micros_t now_us = 0;
  bool boot_latched_closed = false;  // backup-register latch read at boot (BOOT state only)
  bool has_sample = false;           // a new load-cell sample this step
  std::int32_t sample_counts = 0;
  bool has_feedback = false;  // servo position tap fitted and read
  float feedback_deg = 0.0f;  // 0 = open, travel_deg = closed
  bool has_latch_switch = false;
  bool latch_switch_closed = false;
  bool heartbeat = false;  // a valid onboard heartbeat arrived this step
  std::uint8_t mission_phase = 0;
  std::uint8_t heartbeat_flags = 0;  // gatecan::HeartbeatFlag bits of that heartbeat
  bool can_bus_off = false;          // bxCAN error state right now
  bool driver_fault = false;         // a driver poll timed out this step
  Command command{};
};

enum class EventType : std::uint8_t {
  kNone,
  kContact,         // t_us = detection time, value = filtered force (mN)
                    // (GateState::contact_path says which path fired)
  kClosed,          // value = contact-to-closed latency (us)
  kLatchConfirmed,  // t_us = switch time
  kFault,           // value = new fault/warning bits
  kCmdAck,          // cmd = command
  kCmdReject,       // cmd = command, reason
  kStateChange,     // value = new state
  kHeartbeatLost,
  kHeartbeatRestored,
  kReleased,
  kCount
};

struct Event {
  EventType type = EventType::kNone;
  micros_t t_us = 0;
  std::int32_t value = 0;
  CommandType cmd = CommandType::kNone;
  RejectReason reason = RejectReason::kNone;
};

constexpr std::uint8_t kMaxEvents = 8;

struct Outputs {
  std::uint16_t servo_pulse_us = 0;  // 0 = no pulse (BOOT before the decision)
  bool latch_closed = false;         // desired backup-register latch
  bool store_calibration = false;    // Config scale/offset changed: write the flash sector
  float new_scale_n_per_count = 0.0f;
  std::int32_t new_offset_counts = 0;
  Event events[kMaxEvents]{};
  std::uint8_t n_events = 0;
  void push(const Event& e);
};

struct GateState {
  State state = State::kBoot;
  std::uint16_t faults = 0;   // active fault + warning flags
  micros_t entered_us = 0;    // time the current state was entered
  bool servo_closed = false;  // current servo command
  std::uint16_t servo_pulse_us = 0;
  // Load cell bookkeeping.
  std::int32_t ring[kTareSamples]{};
  std::uint8_t ring_head = 0;
  std::uint8_t ring_count = 0;
  std::int32_t tare_counts = 0;
  bool have_sample = false;
  micros_t last_sample_us = 0;
  std::int32_t last_counts = 0;
  micros_t unchanged_since_us = 0;
  std::uint32_t self_test_samples = 0;
  ForceFilter filter{};
  float force_n = 0.0f;     // calibrated, tared
  float filtered_n = 0.0f;  // filter output
  std::uint8_t over_count = 0;
  // Terminal rise (heartbeat flag): active now, last heartbeat that carried it, its counter.
  bool terminal = false;
  bool terminal_flag = false;
  micros_t terminal_hb_us = 0;
  std::uint8_t terminal_over_count = 0;
  float env_hi_n = 0.0f;  // envelope of the median force while ARMED, not terminal (N)
  float env_lo_n = 0.0f;
  float terminal_threshold_n = 0.0f;  // the terminal path's threshold now (see Config)
  std::uint8_t contact_path = 0;      // 1: normal threshold, 2: terminal path (last contact)
  // Closing / closed.
  micros_t contact_us = 0;
  micros_t closed_us = 0;
  bool latch_confirmed = false;
  std::uint32_t last_latency_us = 0;
  // Load on the closed gate (Config::hang_*, load_threshold_n, empty_quiet_us).
  std::uint8_t hang_count = 0;
  bool hanging = false;
  bool closed_empty = false;
  micros_t last_load_us = 0;  // last sample with |median| >= load_threshold_n
  // Heartbeat.
  bool heartbeat_seen = false;
  micros_t last_heartbeat_us = 0;
  std::uint8_t mission_phase = 0;
  // Counters (saturating).
  std::uint16_t contacts = 0;
  std::uint16_t bus_off_count = 0;
  std::uint16_t heartbeat_losses = 0;
  std::uint16_t heartbeat_disarms = 0;  // ARMED -> OPEN for a lost heartbeat
  std::uint16_t rejected_commands = 0;
};

// One control-loop iteration. `cfg` is read only; updates `s`; returns what to do.
Outputs step(const Config& cfg, GateState& s, const Inputs& in);

// Parameter writes and flash writes are allowed only while OPEN (or FAULT outside a latch).
[[nodiscard]] bool config_writable(const GateState& s);

}  // namespace airdock::gate
