// SPDX-License-Identifier: MIT
#include "gate/logic.hpp"

namespace airdock::gate {

const char* to_string(State s) {
  switch (s) {
    case State::kBoot:
      return "BOOT";
    case State::kSelfTest:
      return "SELF_TEST";
    case State::kOpen:
      return "OPEN";
    case State::kArmed:
      return "ARMED";
    case State::kClosing:
      return "CLOSING";
    case State::kClosed:
      return "CLOSED";
    case State::kFault:
      return "FAULT";
    case State::kCount:
      break;
  }
  return "?";
}

void Outputs::push(const Event& e) {
  if (n_events < kMaxEvents) events[n_events++] = e;
}

micros_t travel_time_us(const Config& c) {
  // Servo travel (datasheet speed is quoted per 60 deg) plus one PWM period: the new pulse width
  // takes effect only at the next period start (DESIGN §5 timing budget).
  return static_cast<micros_t>(c.travel_time_us) + c.servo_period_us;
}

bool config_writable(const GateState& s) {
  return s.state == State::kOpen || (s.state == State::kFault && !s.servo_closed);
}

namespace {

std::int32_t ring_mean(const GateState& s) {
  std::int64_t sum = 0;
  for (std::uint8_t i = 0; i < s.ring_count; ++i) sum += s.ring[i];
  return static_cast<std::int32_t>(sum / s.ring_count);
}

void sat_inc(std::uint16_t& c) {
  if (c != 0xFFFFu) ++c;
}

class Stepper {
 public:
  Stepper(const Config& cfg, GateState& s, const Inputs& in) : cfg_(cfg), s_(s), in_(in) {}

  Outputs run() {
    const std::uint16_t faults_before = s_.faults;
    if (s_.state == State::kBoot) boot();
    supervise_heartbeat();
    supervise_can_and_drivers();
    take_sample();
    handle_command();
    run_state();
    o_.servo_pulse_us = s_.servo_pulse_us;
    o_.latch_closed = s_.servo_closed;
    const std::uint16_t raised = static_cast<std::uint16_t>(s_.faults & ~faults_before);
    if (raised != 0) {
      o_.push(
          Event{EventType::kFault, in_.now_us, s_.faults, CommandType::kNone, RejectReason::kNone});
    }
    return o_;
  }

 private:
  void push(EventType t, std::int32_t v) {
    o_.push(Event{t, in_.now_us, v, CommandType::kNone, RejectReason::kNone});
  }

  void enter(State n) {
    s_.state = n;
    s_.entered_us = in_.now_us;
    o_.push(Event{EventType::kStateChange, in_.now_us, static_cast<std::int32_t>(n),
                  CommandType::kNone, RejectReason::kNone});
  }

  void command_servo(bool closed) {
    s_.servo_closed = closed;
    s_.servo_pulse_us = closed ? cfg_.servo_closed_us : cfg_.servo_open_us;
  }

  void boot() {
    s_.last_heartbeat_us = in_.now_us;
    s_.last_sample_us = in_.now_us;
    s_.unchanged_since_us = in_.now_us;
    if (in_.boot_latched_closed) {
      // A reset (watchdog, brown-out) while latched: hold the bar, resume the closed pulse now.
      command_servo(true);
      s_.closed_us = in_.now_us;
      s_.latch_confirmed = false;
      enter(State::kClosed);
    } else {
      command_servo(false);
      start_self_test();
    }
  }

  void start_self_test() {
    s_.faults = static_cast<std::uint16_t>(s_.faults & ~(fault::kStateChanging | fault::kDriver));
    s_.self_test_samples = 0;
    s_.unchanged_since_us = in_.now_us;
    s_.last_sample_us = in_.now_us;
    enter(State::kSelfTest);
  }

  void supervise_heartbeat() {
    if (in_.heartbeat) {
      s_.heartbeat_seen = true;
      s_.last_heartbeat_us = in_.now_us;
      s_.mission_phase = in_.mission_phase;
      s_.terminal_flag = (in_.heartbeat_flags & kHeartbeatTerminalRise) != 0;
      if (s_.terminal_flag) s_.terminal_hb_us = in_.now_us;
      if ((s_.faults & fault::kHeartbeatLost) != 0) {
        s_.faults = static_cast<std::uint16_t>(s_.faults & ~fault::kHeartbeatLost);
        push(EventType::kHeartbeatRestored, 0);
      }
      return;
    }
    const bool lost = in_.now_us - s_.last_heartbeat_us > cfg_.heartbeat_timeout_us;
    if (lost && (s_.faults & fault::kHeartbeatLost) == 0) {
      // Reported only; the servo and the state are deliberately left alone (DESIGN §5).
      s_.faults |= fault::kHeartbeatLost;
      sat_inc(s_.heartbeat_losses);
      push(EventType::kHeartbeatLost, 0);
    }
  }

  void supervise_can_and_drivers() {
    if (in_.can_bus_off) {
      if ((s_.faults & fault::kCanBusOff) == 0) sat_inc(s_.bus_off_count);
      s_.faults |= fault::kCanBusOff;
    } else {
      s_.faults = static_cast<std::uint16_t>(s_.faults & ~fault::kCanBusOff);
    }
    if (in_.driver_fault) s_.faults |= fault::kDriver;
  }

  void take_sample() {
    if (!in_.has_sample) {
      if (s_.state != State::kSelfTest &&
          in_.now_us - s_.last_sample_us > cfg_.disconnect_timeout_us) {
        s_.faults |= fault::kLoadCellDisconnected;
      }
      return;
    }
    const std::int32_t c = in_.sample_counts;
    const float dt_s =
        s_.have_sample ? static_cast<float>(in_.now_us - s_.last_sample_us) * 1.0e-6f : 0.0f;
    if (!s_.have_sample || c != s_.last_counts) s_.unchanged_since_us = in_.now_us;
    s_.have_sample = true;
    s_.last_counts = c;
    s_.last_sample_us = in_.now_us;
    ++s_.self_test_samples;
    s_.ring[s_.ring_head] = c;
    s_.ring_head = static_cast<std::uint8_t>((s_.ring_head + 1u) % kTareSamples);
    if (s_.ring_count < kTareSamples) ++s_.ring_count;
    if (c <= cfg_.counts_min || c >= cfg_.counts_max) s_.faults |= fault::kLoadCellSaturated;
    if (in_.now_us - s_.unchanged_since_us >= cfg_.stuck_time_us) {
      s_.faults |= fault::kLoadCellStuck;
    }
    s_.force_n = cfg_.scale_n_per_count * static_cast<float>(c - s_.tare_counts);
    update_terminal();
    ForceFilterConfig fc = cfg_.filter;
    fc.freeze_above_n = cfg_.threshold_n;
    fc.hold_baseline = s_.terminal;
    s_.filtered_n = s_.filter.update(s_.force_n, dt_s, fc);
    if (s_.state == State::kArmed && !s_.terminal) {
      // Envelope of the median force (tared, before the baseline: a slow alias of the
      // vibration or a manoeuvre load widens it, so it is conservative): each side follows the
      // signal at once outwards and relaxes towards it with vib_decay_s.
      const float x = s_.filter.median_n();
      float k = cfg_.vib_decay_s > 0.0f ? dt_s / cfg_.vib_decay_s : 1.0f;
      if (k > 1.0f) k = 1.0f;
      s_.env_hi_n = x > s_.env_hi_n ? x : s_.env_hi_n + (x - s_.env_hi_n) * k;
      s_.env_lo_n = x < s_.env_lo_n ? x : s_.env_lo_n + (x - s_.env_lo_n) * k;
      float th = cfg_.terminal_vib_factor * (s_.env_hi_n - s_.env_lo_n);
      if (th > cfg_.terminal_threshold_n) th = cfg_.terminal_threshold_n;
      if (th < cfg_.terminal_threshold_min_n) th = cfg_.terminal_threshold_min_n;
      s_.terminal_threshold_n = th;
    }
    update_load();
  }

  // The bar or nothing in the closed gate (Config::hang_*, load_threshold_n, empty_quiet_us):
  // the tared median force, without the manoeuvre baseline (a hanging load is steady: the
  // baseline would absorb it).
  void update_load() {
    const float x = s_.filter.median_n();
    const float ax = x < 0.0f ? -x : x;
    if (ax >= cfg_.load_threshold_n) s_.last_load_us = in_.now_us;
    const bool closed = s_.state == State::kClosed;
    if (closed && x <= -cfg_.hang_threshold_n) {
      if (s_.hang_count < 0xFF) ++s_.hang_count;
    } else {
      s_.hang_count = 0;
    }
    s_.hanging = closed && s_.hang_count >= cfg_.hang_debounce_samples;
  }

  // Closed empty now: CLOSED for empty_quiet_us with fresh samples and no load sensed in that
  // time; any sensor fault means the gauge cannot rule a load out.
  void update_closed_empty() {
    const micros_t now = in_.now_us;
    const micros_t q = cfg_.empty_quiet_us;
    s_.closed_empty = s_.state == State::kClosed && (s_.faults & fault::kSensorMask) == 0 &&
                      s_.have_sample && now - s_.last_sample_us <= cfg_.disconnect_timeout_us &&
                      now - s_.closed_us >= q && now - s_.last_load_us >= q && !s_.hanging;
  }

  // Terminal mode: ARMED, and the latest heartbeat carried the flag and is fresh. Evaluated
  // before each sample is filtered, so the baseline is held from the first sample of the rise.
  void update_terminal() {
    const bool on = s_.state == State::kArmed && s_.terminal_flag &&
                    in_.now_us - s_.terminal_hb_us <= cfg_.terminal_hold_us;
    if (!on) s_.terminal_over_count = 0;
    s_.terminal = on;
  }

  void ack(CommandType t) {
    o_.push(Event{EventType::kCmdAck, in_.now_us, 0, t, RejectReason::kNone});
  }
  void reject(CommandType t, RejectReason r) {
    sat_inc(s_.rejected_commands);
    o_.push(Event{EventType::kCmdReject, in_.now_us, static_cast<std::int32_t>(r), t, r});
  }

  bool tare(CommandType t) {
    if (s_.ring_count < kTareSamples) {
      reject(t, RejectReason::kNotEnoughSamples);
      return false;
    }
    s_.tare_counts = ring_mean(s_);
    s_.filter.reset();
    s_.over_count = 0;
    s_.terminal_over_count = 0;
    // Until the gate has measured the vibration, the terminal path uses its full threshold.
    const float half = cfg_.terminal_vib_factor > 0.0f
                           ? 0.5f * cfg_.terminal_threshold_n / cfg_.terminal_vib_factor
                           : 0.0f;
    s_.env_hi_n = half;
    s_.env_lo_n = -half;
    s_.terminal_threshold_n = cfg_.terminal_threshold_n;
    return true;
  }

  void begin_closing() {
    command_servo(true);  // same iteration as the detection: no queueing, no extra period
    s_.contact_us = in_.now_us;
    s_.latch_confirmed = false;
    s_.hang_count = 0;
    s_.hanging = false;
    s_.closed_empty = false;
    enter(State::kClosing);
  }

  bool release_phase_ok() const {
    const bool fresh = s_.heartbeat_seen && (s_.faults & fault::kHeartbeatLost) == 0;
    const bool phase_ok =
        s_.mission_phase < 32 && ((cfg_.release_phase_mask >> s_.mission_phase) & 1u) != 0;
    return fresh && phase_ok;
  }

  void handle_command() {
    const Command& c = in_.command;
    const State st = s_.state;
    switch (c.type) {
      case CommandType::kNone:
      case CommandType::kCount:
        return;
      case CommandType::kArm:
        if (st != State::kOpen) return reject(c.type, RejectReason::kWrongState);
        if (c.arg_u32 != cfg_.config_hash) return reject(c.type, RejectReason::kHashMismatch);
        if ((s_.faults & fault::kSensorMask) != 0) {
          return reject(c.type, RejectReason::kSensorFault);
        }
        if (!tare(c.type)) return;
        enter(State::kArmed);
        return ack(c.type);
      case CommandType::kDisarm:
        if (st != State::kArmed) return reject(c.type, RejectReason::kWrongState);
        enter(State::kOpen);
        return ack(c.type);
      case CommandType::kTare:
        if (st != State::kOpen && st != State::kArmed) {
          return reject(c.type, RejectReason::kWrongState);
        }
        if (tare(c.type)) ack(c.type);
        return;
      case CommandType::kManualClose:
        if (st != State::kOpen && st != State::kArmed) {
          return reject(c.type, RejectReason::kWrongState);
        }
        begin_closing();
        return ack(c.type);
      case CommandType::kRelease:
        if (!s_.servo_closed || (st != State::kClosed && st != State::kFault)) {
          return reject(c.type, RejectReason::kWrongState);
        }
        if (c.arg_u32 != cfg_.release_code) return reject(c.type, RejectReason::kBadConfirmation);
        if (!release_phase_ok()) return reject(c.type, RejectReason::kPhaseNotAllowed);
        command_servo(false);
        push(EventType::kReleased, 0);
        if (st == State::kClosed) enter(State::kOpen);
        return ack(c.type);
      case CommandType::kSelfTest:
        if (st != State::kOpen && !(st == State::kFault && !s_.servo_closed)) {
          return reject(c.type, RejectReason::kWrongState);
        }
        start_self_test();
        return ack(c.type);
      case CommandType::kClearFault:
        if (st != State::kFault || s_.servo_closed)
          return reject(c.type, RejectReason::kWrongState);
        start_self_test();
        return ack(c.type);
      case CommandType::kReopenEmpty:
        // A close on nothing (a bar on a rim loads the gauge like one on the floor): open again
        // so the follower can re-arm and retry; never while the gauge senses a load.
        if (st != State::kClosed) return reject(c.type, RejectReason::kWrongState);
        if (c.arg_u32 != cfg_.config_hash) return reject(c.type, RejectReason::kHashMismatch);
        update_closed_empty();
        if (!s_.closed_empty) return reject(c.type, RejectReason::kLoadSensed);
        command_servo(false);
        s_.latch_confirmed = false;
        s_.closed_empty = false;
        enter(State::kOpen);
        return ack(c.type);
      case CommandType::kCalibrate: {
        if (st != State::kOpen) return reject(c.type, RejectReason::kWrongState);
        if (c.arg_u32 == 0) return reject(c.type, RejectReason::kBadArgument);
        if (s_.ring_count < kTareSamples) {
          return reject(c.type, RejectReason::kNotEnoughSamples);
        }
        // The zero-load reading is the last tare (TARE with the arm unloaded, then hang the
        // mass, then CALIBRATE); a span under 1000 counts means no mass is hanging.
        const std::int32_t delta = ring_mean(s_) - s_.tare_counts;
        if (delta > -1000 && delta < 1000) return reject(c.type, RejectReason::kBadArgument);
        const float weight_n = static_cast<float>(c.arg_u32) * 1.0e-6f * 9.80665f;
        o_.store_calibration = true;
        o_.new_scale_n_per_count = weight_n / static_cast<float>(delta);
        o_.new_offset_counts = s_.tare_counts;
        return ack(c.type);
      }
    }
  }

  void run_state() {
    const micros_t now = in_.now_us;
    switch (s_.state) {
      case State::kBoot:
      case State::kCount:
        return;
      case State::kSelfTest: {
        if (now - s_.entered_us < cfg_.self_test_window_us) return;
        const float rate_hz = static_cast<float>(s_.self_test_samples) * 1.0e6f /
                              static_cast<float>(now - s_.entered_us);
        if (s_.self_test_samples == 0) {
          s_.faults |= fault::kLoadCellDisconnected;
        } else if (rate_hz < cfg_.min_sample_rate_hz) {
          s_.faults |= fault::kLoadCellTooSlow;
        }
        if (in_.has_feedback) {
          const float err = in_.feedback_deg < 0.0f ? -in_.feedback_deg : in_.feedback_deg;
          if (err > cfg_.feedback_tolerance_deg) s_.faults |= fault::kServoPosition;
        }
        enter((s_.faults & (fault::kStateChanging | fault::kDriver)) != 0 ? State::kFault
                                                                          : State::kOpen);
        return;
      }
      case State::kOpen:
        if ((s_.faults & (fault::kStateChanging | fault::kDriver)) != 0) enter(State::kFault);
        return;
      case State::kArmed:
        if ((s_.faults & (fault::kStateChanging | fault::kDriver)) != 0) {
          enter(State::kFault);
          return;
        }
        if (!s_.terminal && now - s_.last_heartbeat_us > cfg_.heartbeat_disarm_us) {
          // Nobody flies this mission any more (companion crash, unplugged bus): an armed gate
          // would close on whatever it meets on the ground (a hand, a leg).
          sat_inc(s_.heartbeat_disarms);
          s_.over_count = 0;
          enter(State::kOpen);
          return;
        }
        if (!in_.has_sample) return;
        if (s_.filtered_n >= cfg_.threshold_n) {
          if (s_.over_count < 0xFF) ++s_.over_count;
        } else {
          s_.over_count = 0;
        }
        if (s_.terminal && s_.filtered_n >= s_.terminal_threshold_n) {
          if (s_.terminal_over_count < 0xFF) ++s_.terminal_over_count;
        } else {
          s_.terminal_over_count = 0;
        }
        if (s_.over_count >= cfg_.debounce_samples ||
            (s_.terminal && s_.terminal_over_count >= cfg_.terminal_debounce_samples)) {
          s_.contact_path = s_.over_count >= cfg_.debounce_samples ? 1 : 2;
          sat_inc(s_.contacts);
          o_.push(Event{EventType::kContact, now,
                        static_cast<std::int32_t>(s_.filtered_n * 1000.0f), CommandType::kNone,
                        RejectReason::kNone});
          begin_closing();
        }
        return;
      case State::kClosing: {
        check_latch_switch();
        const micros_t elapsed = now - s_.contact_us;
        bool done = false;
        if (in_.has_feedback) {
          float err = in_.feedback_deg - cfg_.travel_deg;
          if (err < 0.0f) err = -err;
          done = err <= cfg_.feedback_tolerance_deg;
          if (!done && elapsed >= 2 * travel_time_us(cfg_) + 50'000) {
            s_.faults |= fault::kServoPosition;
            enter(State::kFault);  // servo stays commanded closed
            return;
          }
        } else {
          done = elapsed >= travel_time_us(cfg_);
        }
        if (done) {
          s_.closed_us = now;
          s_.last_latency_us = static_cast<std::uint32_t>(elapsed);
          o_.push(Event{EventType::kClosed, now, static_cast<std::int32_t>(elapsed),
                        CommandType::kNone, RejectReason::kNone});
          enter(State::kClosed);
        }
        return;
      }
      case State::kClosed:
        check_latch_switch();
        update_closed_empty();
        return;
      case State::kFault:
        return;
    }
  }

  void check_latch_switch() {
    if (in_.has_latch_switch && in_.latch_switch_closed && !s_.latch_confirmed) {
      s_.latch_confirmed = true;
      o_.push(Event{EventType::kLatchConfirmed, in_.now_us, 0, CommandType::kNone,
                    RejectReason::kNone});
    }
  }

  const Config& cfg_;
  GateState& s_;
  const Inputs& in_;
  Outputs o_{};
};

}  // namespace

Outputs step(const Config& cfg, GateState& s, const Inputs& in) {
  return Stepper(cfg, s, in).run();
}

}  // namespace airdock::gate
