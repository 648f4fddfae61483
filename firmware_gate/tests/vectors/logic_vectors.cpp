// SPDX-License-Identifier: MIT
// Scenarios over gate::step with a 1 kHz control loop and a load cell at 80 Hz (HX711) or 1 kHz
// (fast ADC). Forces are turned into counts with the configured calibration, so the vectors
// exercise the calibration path too. Every vector starts from the configuration that flies:
// config_from_params(default_params()) (contact threshold 3 N, terminal path 0.75-1.5 N,
// baseline corner 1.6 Hz, debounce 2), and changes only what it says it changes.
#include "logic_vectors.hpp"

#include <cmath>
#include <cstdint>

#include "gate/logic.hpp"
#include "gate/node.hpp"

namespace airdock::gate::vectors {
namespace {

#define GV_CHECK(cond)                  \
  do {                                  \
    ++ctx.checks;                       \
    if (!(cond)) {                      \
      if (ctx.failed_expr == nullptr) { \
        ctx.failed_expr = #cond;        \
        ctx.failed_line = __LINE__;     \
      }                                 \
      return;                           \
    }                                   \
  } while (0)

constexpr std::uint32_t kHash = 0xC0FFEE11u;
constexpr std::int32_t kZeroCounts = 81'234;

struct EventLog {
  Event e[48]{};
  std::uint8_t n = 0;
  void add(const Outputs& o) {
    for (std::uint8_t i = 0; i < o.n_events; ++i) {
      if (n < 48) e[n++] = o.events[i];
    }
  }
  [[nodiscard]] int count(EventType t) const {
    int c = 0;
    for (std::uint8_t i = 0; i < n; ++i) c += e[i].type == t ? 1 : 0;
    return c;
  }
  [[nodiscard]] const Event* find(EventType t) const {
    for (std::uint8_t i = 0; i < n; ++i) {
      if (e[i].type == t) return &e[i];
    }
    return nullptr;
  }
  [[nodiscard]] const Event* last(EventType t) const {
    for (int i = n - 1; i >= 0; --i) {
      if (e[i].type == t) return &e[i];
    }
    return nullptr;
  }
  void clear() { n = 0; }
};

// A 1 kHz control loop around gate::step with a scripted load cell and heartbeat.
struct Bench {
  explicit Bench(VectorCtx& c, micros_t sample_period_us = 12'500)
      : ctx(c), period_us(sample_period_us) {
    config_from_params(gatecan::default_params(), cfg);
    cfg.config_hash = kHash;  // ARM quotes this one (the real hash: node_test)
    cfg.offset_counts = kZeroCounts;
    cfg.release_phase_mask = 1u << 5;
    next_sample_us = now_us;
  }
  VectorCtx& ctx;
  Config cfg{};
  GateState s{};
  micros_t now_us = 1'000;
  micros_t period_us;
  micros_t next_sample_us;
  float force_n = 0.0f;
  bool sensor_connected = true;
  bool stuck = false;
  std::int32_t forced_counts = 0;
  bool use_forced_counts = false;
  bool heartbeat_on = true;
  std::uint8_t phase = 5;
  std::uint8_t hb_flags = 0;  // heartbeat flags (kHeartbeatTerminalRise)
  micros_t next_hb_us = 0;
  bool boot_latched = false;
  bool has_feedback = false;
  float feedback_deg = 0.0f;
  bool has_latch = false;
  bool latch_closed = false;
  bool bus_off = false;
  Outputs out{};
  EventLog log{};
  bool sampled = false;

  [[nodiscard]] std::int32_t counts_for(float f) const {
    return kZeroCounts + static_cast<std::int32_t>(std::lround(f / cfg.scale_n_per_count));
  }

  const Outputs& tick(Command cmd = {}) {
    Inputs in{};
    in.now_us = now_us;
    in.boot_latched_closed = boot_latched;
    sampled = false;
    if (now_us >= next_sample_us) {
      next_sample_us += period_us;
      if (sensor_connected) {
        in.has_sample = true;
        in.sample_counts = use_forced_counts ? forced_counts
                           : stuck
                               ? kZeroCounts
                               : counts_for(force_n) + static_cast<std::int32_t>(now_us / 1000 % 7);
        sampled = true;
      }
    }
    if (heartbeat_on && now_us >= next_hb_us) {
      next_hb_us = now_us + 100'000;
      in.heartbeat = true;
      in.mission_phase = phase;
      in.heartbeat_flags = hb_flags;
    }
    in.has_feedback = has_feedback;
    in.feedback_deg = feedback_deg;
    in.has_latch_switch = has_latch;
    in.latch_switch_closed = latch_closed;
    in.can_bus_off = bus_off;
    in.command = cmd;
    if (ctx.before_step != nullptr) ctx.before_step();
    out = step(cfg, s, in);
    if (ctx.after_step != nullptr) ctx.after_step();
    log.add(out);
    now_us += 1'000;
    return out;
  }
  void run_ms(int ms) {
    for (int i = 0; i < ms; ++i) tick();
  }
  // The onboard side sends a heartbeat at once when its flags change (gatelink).
  void set_hb_flags(std::uint8_t f) {
    hb_flags = f;
    next_hb_us = now_us;
  }
  // Boots, passes self-test, and arms with the right hash.
  bool to_armed() {
    run_ms(300);
    if (s.state != State::kOpen) return false;
    tick(Command{CommandType::kArm, kHash});
    return s.state == State::kArmed;
  }
};

// The logic's own defaults are the flown ones: Config{} equals what config_from_params makes of
// the default parameters (the one table in gatecan/params.hpp), field by field, and those are
// the documented values (3 N, terminal 0.75-1.5 N, 1.6 Hz corner, 50 Hz servo, 80 ms travel).
void config_defaults_are_the_flown_ones(VectorCtx& ctx) {
  const Config d{};
  Config f{};
  config_from_params(gatecan::default_params(), f);
  GV_CHECK(d.threshold_n == f.threshold_n);
  GV_CHECK(d.threshold_n == 3.0f);
  GV_CHECK(d.debounce_samples == f.debounce_samples);
  GV_CHECK(d.terminal_threshold_n == f.terminal_threshold_n);
  GV_CHECK(d.terminal_threshold_n == 1.5f);
  GV_CHECK(d.terminal_threshold_min_n == f.terminal_threshold_min_n);
  GV_CHECK(d.terminal_threshold_min_n == 0.75f);
  GV_CHECK(d.filter.baseline_tau_s == f.filter.baseline_tau_s);
  GV_CHECK(std::fabs(d.filter.baseline_tau_s - 1.0f / (6.2831853f * 1.6f)) < 1.0e-6f);
  GV_CHECK(d.filter.freeze_above_n == f.threshold_n);
  GV_CHECK(d.filter.baseline_slew_nps == f.filter.baseline_slew_nps);
  GV_CHECK(d.servo_open_us == f.servo_open_us);
  GV_CHECK(d.servo_closed_us == f.servo_closed_us);
  GV_CHECK(d.servo_period_us == f.servo_period_us);
  GV_CHECK(d.servo_period_us == 20'000);
  GV_CHECK(d.travel_deg == f.travel_deg);
  GV_CHECK(d.travel_time_us == f.travel_time_us);
  GV_CHECK(d.heartbeat_timeout_us == f.heartbeat_timeout_us);
  GV_CHECK(d.scale_n_per_count == f.scale_n_per_count);
  GV_CHECK(d.offset_counts == f.offset_counts);
  GV_CHECK(d.counts_min == f.counts_min);
  GV_CHECK(d.counts_max == f.counts_max);
  GV_CHECK(d.min_sample_rate_hz == f.min_sample_rate_hz);
}

void boot_self_test_open(VectorCtx& ctx) {
  Bench b(ctx);
  b.tick();
  GV_CHECK(b.s.state == State::kSelfTest);
  GV_CHECK(b.out.servo_pulse_us == b.cfg.servo_open_us);
  b.run_ms(300);
  GV_CHECK(b.s.state == State::kOpen);
  GV_CHECK(b.s.faults == 0);
  GV_CHECK(!b.out.latch_closed);
}

void self_test_10hz_is_too_slow(VectorCtx& ctx) {
  Bench b(ctx, 100'000);
  b.run_ms(300);
  GV_CHECK(b.s.state == State::kFault);
  GV_CHECK((b.s.faults & fault::kLoadCellTooSlow) != 0);
  GV_CHECK(b.log.count(EventType::kFault) == 1);
}

void self_test_no_data_ready_is_disconnected(VectorCtx& ctx) {
  Bench b(ctx);
  b.sensor_connected = false;
  b.run_ms(300);
  GV_CHECK(b.s.state == State::kFault);
  GV_CHECK((b.s.faults & fault::kLoadCellDisconnected) != 0);
}

void self_test_servo_feedback_checked(VectorCtx& ctx) {
  Bench b(ctx);
  b.has_feedback = true;
  b.feedback_deg = 30.0f;  // stuck half way
  b.run_ms(300);
  GV_CHECK(b.s.state == State::kFault);
  GV_CHECK((b.s.faults & fault::kServoPosition) != 0);
  // The fault clears by a self-test once the servo reads open.
  b.feedback_deg = 1.0f;
  b.tick(Command{CommandType::kClearFault, 0});
  GV_CHECK(b.s.state == State::kSelfTest);
  b.run_ms(300);
  GV_CHECK(b.s.state == State::kOpen);
  b.tick(Command{CommandType::kClearFault, 0});
  GV_CHECK(b.log.last(EventType::kCmdReject)->reason == RejectReason::kWrongState);
}

void boot_latched_resumes_closed(VectorCtx& ctx) {
  Bench b(ctx);
  b.boot_latched = true;
  b.tick();
  GV_CHECK(b.s.state == State::kClosed);
  GV_CHECK(b.out.servo_pulse_us == b.cfg.servo_closed_us);
  GV_CHECK(b.out.latch_closed);
  b.heartbeat_on = false;
  b.run_ms(2'000);
  GV_CHECK(b.s.state == State::kClosed);
  GV_CHECK(b.out.servo_pulse_us == b.cfg.servo_closed_us);
}

void arm_quotes_hash_and_tares(VectorCtx& ctx) {
  Bench b(ctx);
  b.run_ms(300);
  b.force_n = 0.7f;  // a steady preload: tare must remove it
  b.run_ms(300);
  b.tick(Command{CommandType::kArm, kHash ^ 1u});
  GV_CHECK(b.s.state == State::kOpen);
  const Event* r = b.log.last(EventType::kCmdReject);
  GV_CHECK(r != nullptr && r->reason == RejectReason::kHashMismatch && r->cmd == CommandType::kArm);
  b.tick(Command{CommandType::kArm, kHash});
  GV_CHECK(b.s.state == State::kArmed);
  GV_CHECK(b.log.last(EventType::kCmdAck)->cmd == CommandType::kArm);
  b.run_ms(100);
  GV_CHECK(std::fabs(b.s.force_n) < 0.05f);
  // ARM again while armed: wrong state.
  b.tick(Command{CommandType::kArm, kHash});
  GV_CHECK(b.log.last(EventType::kCmdReject)->reason == RejectReason::kWrongState);
  b.tick(Command{CommandType::kDisarm, 0});
  GV_CHECK(b.s.state == State::kOpen);
  b.tick(Command{CommandType::kDisarm, 0});
  GV_CHECK(b.log.last(EventType::kCmdReject)->reason == RejectReason::kWrongState);
}

void arm_refused_on_sensor_fault(VectorCtx& ctx) {
  Bench b(ctx, 100'000);  // too slow -> FAULT
  b.run_ms(300);
  b.tick(Command{CommandType::kArm, kHash});
  GV_CHECK(b.s.state == State::kFault);
  GV_CHECK(b.log.last(EventType::kCmdReject)->reason == RejectReason::kWrongState);
}

void contact_closes_in_same_iteration(VectorCtx& ctx) {
  Bench b(ctx);
  GV_CHECK(b.to_armed());
  b.run_ms(200);
  b.force_n = 5.0f;
  int iterations = 0;
  while (b.s.state == State::kArmed && iterations < 200) {
    b.tick();
    ++iterations;
  }
  GV_CHECK(b.s.state == State::kClosing);
  // The step that detected contact already carries the closed pulse and the latch.
  GV_CHECK(b.out.servo_pulse_us == b.cfg.servo_closed_us);
  GV_CHECK(b.out.latch_closed);
  const Event* c = b.log.find(EventType::kContact);
  GV_CHECK(c != nullptr);
  GV_CHECK(c->value > 2000);
  // Median delay 1 sample + debounce 2 samples: detection on the 3rd sample after the step.
  GV_CHECK(iterations <= 3 * 13);
  const micros_t contact_us = c->t_us;
  b.run_ms(150);
  GV_CHECK(b.s.state == State::kClosed);
  const Event* cl = b.log.find(EventType::kClosed);
  GV_CHECK(cl != nullptr);
  GV_CHECK(cl->value == static_cast<std::int32_t>(travel_time_us(b.cfg)));
  GV_CHECK(cl->t_us - contact_us == travel_time_us(b.cfg));
  GV_CHECK(b.s.contacts == 1);
}

void single_spike_does_not_close(VectorCtx& ctx) {
  Bench b(ctx, 1'000);
  b.cfg.debounce_samples = 3;
  GV_CHECK(b.to_armed());
  b.run_ms(100);
  for (int k = 0; k < 20; ++k) {
    b.force_n = 50.0f;  // one-sample spike (1 kHz): the median removes it
    b.tick();
    b.force_n = 0.0f;
    b.run_ms(20);
  }
  for (int k = 0; k < 20; ++k) {
    b.force_n = 50.0f;  // two-sample pulses pass the median but not a 3-sample debounce
    b.tick();
    b.tick();
    b.force_n = 0.0f;
    b.run_ms(20);
  }
  GV_CHECK(b.s.state == State::kArmed);
  GV_CHECK(b.log.count(EventType::kContact) == 0);
}

void heartbeat_loss_reported_never_moves_servo(VectorCtx& ctx) {
  Bench b(ctx);
  GV_CHECK(b.to_armed());
  b.heartbeat_on = false;
  b.run_ms(700);
  GV_CHECK((b.s.faults & fault::kHeartbeatLost) != 0);
  GV_CHECK(b.s.state == State::kArmed);
  GV_CHECK(b.out.servo_pulse_us == b.cfg.servo_open_us);
  GV_CHECK(b.s.heartbeat_losses == 1);
  GV_CHECK(b.log.count(EventType::kHeartbeatLost) == 1);
  b.heartbeat_on = true;
  b.run_ms(2);
  GV_CHECK((b.s.faults & fault::kHeartbeatLost) == 0);
  GV_CHECK(b.log.count(EventType::kHeartbeatRestored) == 1);
  b.tick(Command{CommandType::kManualClose, 0});
  b.run_ms(200);
  GV_CHECK(b.s.state == State::kClosed);
  b.heartbeat_on = false;
  b.run_ms(2'000);
  GV_CHECK(b.s.state == State::kClosed);
  GV_CHECK(b.out.servo_pulse_us == b.cfg.servo_closed_us);
  GV_CHECK(b.s.heartbeat_losses == 2);
}

void release_needs_code_and_phase(VectorCtx& ctx) {
  Bench b(ctx);
  GV_CHECK(b.to_armed());
  b.tick(Command{CommandType::kRelease, b.cfg.release_code});
  GV_CHECK(b.log.last(EventType::kCmdReject)->reason == RejectReason::kWrongState);
  b.force_n = 6.0f;
  b.run_ms(200);
  GV_CHECK(b.s.state == State::kClosed);
  b.tick(Command{CommandType::kRelease, b.cfg.release_code + 1u});
  GV_CHECK(b.log.last(EventType::kCmdReject)->reason == RejectReason::kBadConfirmation);
  b.phase = 2;  // a phase that does not allow release
  b.run_ms(150);
  b.tick(Command{CommandType::kRelease, b.cfg.release_code});
  GV_CHECK(b.log.last(EventType::kCmdReject)->reason == RejectReason::kPhaseNotAllowed);
  b.heartbeat_on = false;  // allowed phase but stale heartbeat
  b.phase = 5;
  b.run_ms(700);
  b.tick(Command{CommandType::kRelease, b.cfg.release_code});
  GV_CHECK(b.log.last(EventType::kCmdReject)->reason == RejectReason::kPhaseNotAllowed);
  GV_CHECK(b.s.state == State::kClosed);
  GV_CHECK(b.s.rejected_commands == 4);
  b.heartbeat_on = true;
  b.run_ms(2);
  b.tick(Command{CommandType::kRelease, b.cfg.release_code});
  GV_CHECK(b.s.state == State::kOpen);
  GV_CHECK(b.out.servo_pulse_us == b.cfg.servo_open_us);
  GV_CHECK(!b.out.latch_closed);
  GV_CHECK(b.log.count(EventType::kReleased) == 1);
}

void sensor_stuck_saturated_disconnected(VectorCtx& ctx) {
  {
    Bench b(ctx);
    GV_CHECK(b.to_armed());
    b.stuck = true;
    b.run_ms(700);
    GV_CHECK(b.s.state == State::kFault);
    GV_CHECK((b.s.faults & fault::kLoadCellStuck) != 0);
    GV_CHECK(b.out.servo_pulse_us == b.cfg.servo_open_us);
  }
  {
    Bench b(ctx);
    GV_CHECK(b.to_armed());
    b.use_forced_counts = true;
    b.forced_counts = b.cfg.counts_max;
    b.run_ms(20);
    GV_CHECK(b.s.state == State::kFault);
    GV_CHECK((b.s.faults & fault::kLoadCellSaturated) != 0);
  }
  {
    Bench b(ctx);
    GV_CHECK(b.to_armed());
    b.sensor_connected = false;
    b.run_ms(250);
    GV_CHECK(b.s.state == State::kFault);
    GV_CHECK((b.s.faults & fault::kLoadCellDisconnected) != 0);
    // Recovers through a self-test once samples flow again.
    b.sensor_connected = true;
    b.tick(Command{CommandType::kSelfTest, 0});
    b.run_ms(300);
    GV_CHECK(b.s.state == State::kOpen);
  }
  {
    // A sensor fault after closing does not open the gate.
    Bench b(ctx);
    GV_CHECK(b.to_armed());
    b.tick(Command{CommandType::kManualClose, 0});
    b.run_ms(200);
    b.sensor_connected = false;
    b.run_ms(500);
    GV_CHECK(b.s.state == State::kClosed);
    GV_CHECK((b.s.faults & fault::kLoadCellDisconnected) != 0);
    GV_CHECK(b.out.servo_pulse_us == b.cfg.servo_closed_us);
  }
}

void servo_feedback_and_position_fault(VectorCtx& ctx) {
  {
    Bench b(ctx);
    b.has_feedback = true;
    GV_CHECK(b.to_armed());
    b.tick(Command{CommandType::kManualClose, 0});
    b.run_ms(30);
    b.feedback_deg = b.cfg.travel_deg - 1.0f;  // feedback arrives before the nominal travel time
    b.tick();
    GV_CHECK(b.s.state == State::kClosed);
    GV_CHECK(b.log.find(EventType::kClosed)->value < travel_time_us(b.cfg));
  }
  {
    Bench b(ctx);
    b.has_feedback = true;
    GV_CHECK(b.to_armed());
    b.tick(Command{CommandType::kManualClose, 0});
    b.feedback_deg = 20.0f;  // jammed
    b.run_ms(400);
    GV_CHECK(b.s.state == State::kFault);
    GV_CHECK((b.s.faults & fault::kServoPosition) != 0);
    GV_CHECK(b.out.servo_pulse_us == b.cfg.servo_closed_us);
    GV_CHECK(b.out.latch_closed);
    // A self-test may not run while the servo holds closed.
    b.tick(Command{CommandType::kSelfTest, 0});
    GV_CHECK(b.log.last(EventType::kCmdReject)->reason == RejectReason::kWrongState);
  }
}

void latch_switch_confirms(VectorCtx& ctx) {
  Bench b(ctx);
  b.has_latch = true;
  GV_CHECK(b.to_armed());
  b.tick(Command{CommandType::kManualClose, 0});
  b.run_ms(150);
  GV_CHECK(b.s.state == State::kClosed);
  GV_CHECK(b.log.count(EventType::kLatchConfirmed) == 0);
  b.latch_closed = true;
  b.run_ms(10);
  GV_CHECK(b.log.count(EventType::kLatchConfirmed) == 1);
}

void bus_off_counted_never_moves(VectorCtx& ctx) {
  Bench b(ctx);
  GV_CHECK(b.to_armed());
  for (int k = 0; k < 3; ++k) {
    b.bus_off = true;
    b.run_ms(5);
    GV_CHECK((b.s.faults & fault::kCanBusOff) != 0);
    GV_CHECK(b.s.state == State::kArmed);
    b.bus_off = false;
    b.run_ms(5);
    GV_CHECK((b.s.faults & fault::kCanBusOff) == 0);
  }
  GV_CHECK(b.s.bus_off_count == 3);
  GV_CHECK(b.log.count(EventType::kFault) == 3);
}

void calibrate_with_known_mass(VectorCtx& ctx) {
  Bench b(ctx);
  b.run_ms(300);
  b.tick(Command{CommandType::kTare, 0});
  GV_CHECK(b.log.last(EventType::kCmdAck)->cmd == CommandType::kTare);
  // 500 g hanging: true scale is the Bench's 1e-4 N/count.
  b.force_n = 0.5f * 9.80665f;
  b.run_ms(300);
  const Outputs& o = b.tick(Command{CommandType::kCalibrate, 500'000});
  GV_CHECK(o.store_calibration);
  GV_CHECK(std::fabs(o.new_scale_n_per_count - b.cfg.scale_n_per_count) <
           0.02f * b.cfg.scale_n_per_count);
  GV_CHECK(std::abs(o.new_offset_counts - kZeroCounts) < 8);
  b.tick(Command{CommandType::kCalibrate, 0});
  GV_CHECK(b.log.last(EventType::kCmdReject)->reason == RejectReason::kBadArgument);
  b.force_n = 0.0f;
  b.run_ms(300);
  b.tick(Command{CommandType::kCalibrate, 500'000});  // nothing hanging
  GV_CHECK(b.log.last(EventType::kCmdReject)->reason == RejectReason::kBadArgument);
  GV_CHECK(config_writable(b.s));
  b.tick(Command{CommandType::kArm, kHash});
  GV_CHECK(!config_writable(b.s));
  b.tick(Command{CommandType::kCalibrate, 500'000});
  GV_CHECK(b.log.last(EventType::kCmdReject)->reason == RejectReason::kWrongState);
}

void manual_close_and_wrong_states(VectorCtx& ctx) {
  Bench b(ctx);
  b.tick(Command{CommandType::kManualClose, 0});  // SELF_TEST
  GV_CHECK(b.log.last(EventType::kCmdReject)->reason == RejectReason::kWrongState);
  b.run_ms(300);
  b.tick(Command{CommandType::kManualClose, 0});
  GV_CHECK(b.s.state == State::kClosing);
  GV_CHECK(b.out.servo_pulse_us == b.cfg.servo_closed_us);
  b.tick(Command{CommandType::kTare, 0});
  GV_CHECK(b.log.last(EventType::kCmdReject)->reason == RejectReason::kWrongState);
  b.run_ms(150);
  GV_CHECK(b.s.state == State::kClosed);
  // Every command was answered exactly once.
  GV_CHECK(b.log.count(EventType::kCmdAck) + b.log.count(EventType::kCmdReject) == 3);
}

void time_beyond_32_bits(VectorCtx& ctx) {
  // The logic runs on 64-bit time: a gate that has been up past the 32-bit wrap (71.6 min)
  // behaves the same.
  Bench b(ctx);
  b.now_us = (micros_t{1} << 32) - 150'000;
  b.next_sample_us = b.now_us;
  b.next_hb_us = b.now_us;
  GV_CHECK(b.to_armed());
  b.force_n = 5.0f;
  b.run_ms(200);
  GV_CHECK(b.s.state == State::kClosed);
  GV_CHECK(b.log.find(EventType::kClosed)->value ==
           static_cast<std::int32_t>(travel_time_us(b.cfg)));
  GV_CHECK((b.s.faults & fault::kHeartbeatLost) == 0);
}

// Deterministic generator for the vibration and manoeuvre traces.
struct XorShift {
  std::uint32_t x;
  float uniform() {  // [-1, 1)
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return static_cast<float>(x >> 8) * (2.0f / 16777216.0f) - 1.0f;
  }
};

// Hover vibration (blade-pass 120-180 Hz, 0.6 N, drifting) + manoeuvre loads (two slow
// raised-cosine loads from the tared hover up to ~4 N, the arm's inertial load under climbs and
// turns, at most ~7.5 N/s) + noise. Starts at 0 N with zero slope: the gate is tared in hover.
struct Trace {
  explicit Trace(std::uint32_t seed) : rng{seed} {
    vib_hz = 150.0f + 30.0f * rng.uniform();
    a1 = 1.5f * (0.8f + 0.2f * rng.uniform());
    a2 = 0.8f * (0.8f + 0.2f * rng.uniform());
    f1 = 0.3f * (0.9f + 0.1f * rng.uniform());
    f2 = 0.9f * (0.9f + 0.1f * rng.uniform());
  }
  XorShift rng;
  float vib_hz, a1, a2, f1, f2;
  float at(micros_t t_us) {
    const float t = static_cast<float>(t_us % 100'000'000) * 1.0e-6f;
    constexpr float kTwoPi = 6.2831853f;
    const float vib =
        0.6f * std::sin(kTwoPi * vib_hz * t) * (0.8f + 0.2f * std::sin(kTwoPi * 0.7f * t));
    const float man =
        a1 * (1.0f - std::cos(kTwoPi * f1 * t)) + a2 * (1.0f - std::cos(kTwoPi * f2 * t));
    const float noise = 0.03f * (rng.uniform() + rng.uniform() + rng.uniform());
    return vib + man + noise;
  }
};

// baseline_tau_s: the flown 1 / (2 pi 1.6 Hz) = 0.0995 s (FilterCutoff_dHz = 16) and, for one
// seed, 1 / (2 pi 30 Hz) = 5.3 ms (FilterCutoff_dHz = 300, a fast baseline a user could set).
void no_false_close(VectorCtx& ctx, micros_t period_us, std::uint32_t seed, int seconds,
                    float baseline_tau_s) {
  Bench b(ctx, period_us);
  b.cfg.debounce_samples = period_us <= 1'000 ? 3 : 2;
  b.cfg.filter.baseline_tau_s = baseline_tau_s;
  GV_CHECK(b.to_armed());
  Trace tr(seed);
  int raw_over = 0;
  int raw_over_max = 0;
  const micros_t t0 = b.now_us;
  while (b.now_us - t0 < static_cast<micros_t>(seconds) * 1'000'000) {
    b.force_n = tr.at(b.now_us - t0);
    b.tick();
    if (b.sampled) {
      // What a bare threshold on the tared force would do.
      raw_over = b.s.force_n >= b.cfg.threshold_n ? raw_over + 1 : 0;
      if (raw_over > raw_over_max) raw_over_max = raw_over;
    }
  }
  GV_CHECK(b.s.state == State::kArmed);
  GV_CHECK(b.log.count(EventType::kContact) == 0);
  // The trace is hard: an unfiltered threshold with the same debounce would have closed.
  GV_CHECK(raw_over_max >= b.cfg.debounce_samples);
  // And a real contact on top of the same loads is still caught quickly.
  const micros_t contact_at = b.now_us;
  int it = 0;
  while (b.s.state == State::kArmed && it < 500) {
    b.force_n = tr.at(b.now_us - t0) + 6.0f;
    b.tick();
    ++it;
  }
  GV_CHECK(b.s.state == State::kClosing);
  GV_CHECK(b.log.find(EventType::kContact)->t_us - contact_at <=
           (b.cfg.debounce_samples + 2) * period_us);
}

void no_false_close_hx711(VectorCtx& ctx) {
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    no_false_close(ctx, 12'500, seed * 7919u, 20,
                   seed == 3 ? 0.0053f : param_map::baseline_tau_s(16));
    if (ctx.failed_expr != nullptr) return;
  }
}

void no_false_close_fast_adc(VectorCtx& ctx) {
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    no_false_close(ctx, 1'000, seed * 104729u, 20,
                   seed == 3 ? 0.0053f : param_map::baseline_tau_s(16));
    if (ctx.failed_expr != nullptr) return;
  }
}

// ---- Terminal rise (heartbeat flag kHeartbeatTerminalRise): held baseline, 0.75-1.5 N path.

// Hover vibration as in Trace (0.6 N at 150-180 Hz, drifting) and noise, plus what is left of the
// manoeuvre loads in the straight constant-velocity rise: the tracking loop's corrections,
// +-1 m/s^2 at 1-2 Hz on a 0.2 kg effective arm = +-0.2 N (the bench's arm is 0.03 kg).
struct TerminalTrace {
  // vib_hz_n > 0: that blade-pass frequency (the bench's world: 110 Hz) instead of 150-180 Hz.
  explicit TerminalTrace(std::uint32_t seed, float vib_amp_n = 0.6f, float residual_n = 0.2f,
                         float vib_hz_n = 0.0f)
      : rng{seed}, vib(vib_amp_n), res(residual_n) {
    vib_hz = 150.0f + 30.0f * rng.uniform();
    if (vib_hz_n > 0.0f) vib_hz = vib_hz_n + 2.0f * rng.uniform();
    f1 = 1.5f + 0.5f * rng.uniform();
  }
  XorShift rng;
  float vib;
  float res;
  float vib_hz, f1;
  float at(micros_t t_us) {
    const float t = static_cast<float>(t_us % 100'000'000) * 1.0e-6f;
    constexpr float kTwoPi = 6.2831853f;
    const float v =
        vib * std::sin(kTwoPi * vib_hz * t) * (0.8f + 0.2f * std::sin(kTwoPi * 0.7f * t));
    const float residual = res * std::sin(kTwoPi * f1 * t);
    const float noise = 0.03f * (rng.uniform() + rng.uniform() + rng.uniform());
    return v + residual + noise;
  }
};

// Finding 1 (bench paper-s01): the bar rests on the arm while the follower's disturbance estimate
// integrates the stall, the force grows 0.5 -> 6.3 N over 1.3 s (~4.5 N/s). The normal path's
// baseline (tau 0.1 s, 30 N/s) follows it with a lag of rate * tau = 0.45 N: never a contact. With
// the terminal flag the baseline is held and the terminal path (1.5 N right after the tare)
// fires within 0.25 s of the ramp.
void terminal_slow_ramp_detected(VectorCtx& ctx) {
  for (int with_flag = 0; with_flag <= 1; ++with_flag) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
      Bench b(ctx);
      GV_CHECK(b.to_armed());
      TerminalTrace tr(seed * 31337u);
      if (with_flag == 1) b.set_hb_flags(kHeartbeatTerminalRise);
      const micros_t t0 = b.now_us;
      while (b.now_us - t0 < 500'000) {  // 0.5 s of the rise before the touch
        b.force_n = tr.at(b.now_us - t0);
        b.tick();
      }
      GV_CHECK(b.s.state == State::kArmed);
      GV_CHECK(b.s.terminal == (with_flag == 1));
      const micros_t ramp_at = b.now_us;
      while (b.s.state == State::kArmed && b.now_us - ramp_at < 1'300'000) {
        b.force_n =
            tr.at(b.now_us - t0) + 0.5f + 4.5f * static_cast<float>(b.now_us - ramp_at) * 1e-6f;
        b.tick();
      }
      if (with_flag == 0) {
        GV_CHECK(b.s.state == State::kArmed);  // the problem: 6.3 N on the arm, gate still open
        GV_CHECK(b.log.count(EventType::kContact) == 0);
      } else {
        GV_CHECK(b.s.state == State::kClosing);
        const Event* c = b.log.find(EventType::kContact);
        GV_CHECK(c != nullptr);
        GV_CHECK(b.s.contact_path == 2);
        // 1.5 N reached 0.22 s into the ramp (0.5 N + 4.5 N/s), +1 sample of the median, the
        // +-0.2 N residual/vibration and the sampling: within 0.25 s.
        GV_CHECK(c->t_us - ramp_at <= 250'000);
      }
    }
  }
}

// Finding 2 (bench paper-s03): the light bar bounces off the floor, 1.4-2 N for ~50 ms (half a
// period of the 0.8 kg platform on the 3000 N/m arm), too short and too low for the normal path
// (3 N for two samples after the median). Vibration as the bench's world (0.3 N at hover). As in
// a mission, the gate is ARMED in hover for 2 s before the rise, so the terminal threshold has
// come down from its 1.5 N maximum (set at the tare) to the quiet airframe's 0.75 N floor; a
// rise that starts at the tare keeps 1.5 N, and a 1.8 N half-sine of 50 ms sampled at 80 Hz can
// then stay below it after the median (docs/gate.md).
void terminal_light_touch_detected(VectorCtx& ctx) {
  constexpr float kPeakN = 1.8f;
  constexpr micros_t kTouchUs = 50'000;
  for (int with_flag = 0; with_flag <= 1; ++with_flag) {
    for (micros_t offset = 0; offset < 12'500; offset += 2'500) {  // phase to the HX711 samples
      Bench b(ctx);
      GV_CHECK(b.to_armed());
      TerminalTrace tr(static_cast<std::uint32_t>(offset) + 7u, 0.3f);
      const micros_t t0 = b.now_us;
      while (b.now_us - t0 < 2'000'000) {  // hover, ARMED, before the rise
        b.force_n = tr.at(b.now_us - t0);
        b.tick();
      }
      GV_CHECK(b.s.terminal_threshold_n < b.cfg.terminal_threshold_n);
      if (with_flag == 1) b.set_hb_flags(kHeartbeatTerminalRise);
      const micros_t touch_at = t0 + 2'400'000 + offset;
      while (b.now_us - t0 < 2'700'000) {
        float f = tr.at(b.now_us - t0);
        if (b.now_us >= touch_at && b.now_us < touch_at + kTouchUs) {
          f += kPeakN * std::sin(3.14159265f * static_cast<float>(b.now_us - touch_at) /
                                 static_cast<float>(kTouchUs));
        }
        b.force_n = f;
        b.tick();
      }
      if (with_flag == 0) {
        GV_CHECK(b.log.count(EventType::kContact) == 0);  // the normal path misses it
      } else {
        const Event* c = b.log.find(EventType::kContact);
        GV_CHECK(c != nullptr);
        GV_CHECK(c->t_us - touch_at <= kTouchUs + 12'500);  // before the bar has left
        GV_CHECK(b.s.state == State::kClosed);
      }
    }
  }
}

// 20 s of terminal flag over hover vibration and the rise's residual loads: no contact; then a
// real 6 N contact still closes after the normal path's delay (3 samples) or sooner.
void terminal_no_false_close(VectorCtx& ctx) {
  const micros_t periods[] = {12'500, 1'000};
  for (micros_t period : periods) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
      Bench b(ctx, period);
      b.cfg.debounce_samples = period <= 1'000 ? 3 : 2;
      GV_CHECK(b.to_armed());
      b.set_hb_flags(kHeartbeatTerminalRise);
      TerminalTrace tr(seed * 7919u + static_cast<std::uint32_t>(period));
      const micros_t t0 = b.now_us;
      while (b.now_us - t0 < 20'000'000) {
        b.force_n = tr.at(b.now_us - t0);
        b.tick();
      }
      GV_CHECK(b.s.terminal);
      GV_CHECK(b.s.state == State::kArmed);
      GV_CHECK(b.log.count(EventType::kContact) == 0);
      const micros_t contact_at = b.now_us;
      while (b.s.state == State::kArmed && b.now_us - contact_at < 500'000) {
        b.force_n = tr.at(b.now_us - t0) + 6.0f;
        b.tick();
      }
      GV_CHECK(b.s.state == State::kClosing);
      GV_CHECK(b.log.find(EventType::kContact)->t_us - contact_at <=
               (b.cfg.debounce_samples + 2) * period);
    }
  }
}

// The terminal mode lasts only while fresh heartbeats carry the flag and the gate is ARMED: it
// ends at once with a heartbeat without it, terminal_hold_us after the last one with it; then
// manoeuvre loads go into the baseline again (a 1.5 N climb load does not close the gate).
void terminal_mode_ends_with_flag_or_heartbeat(VectorCtx& ctx) {
  Bench b(ctx);
  b.set_hb_flags(kHeartbeatTerminalRise);
  b.run_ms(300);
  GV_CHECK(b.s.state == State::kOpen);
  GV_CHECK(!b.s.terminal);  // not armed: never terminal
  b.tick(Command{CommandType::kArm, kHash});
  b.run_ms(50);
  GV_CHECK(b.s.terminal);
  b.set_hb_flags(0);  // rise over: the go-around's manoeuvre loads follow
  b.run_ms(20);
  GV_CHECK(!b.s.terminal);
  b.force_n = 1.5f;  // sustained manoeuvre load below the normal threshold
  b.run_ms(1000);
  GV_CHECK(b.s.state == State::kArmed);
  GV_CHECK(b.log.count(EventType::kContact) == 0);
  GV_CHECK(b.s.filter.baseline_n() > 1.3f);
  // Flag on, then the heartbeat falls silent: terminal ends terminal_hold_us after it.
  b.set_hb_flags(kHeartbeatTerminalRise);
  b.run_ms(5);
  GV_CHECK(b.s.terminal);
  b.heartbeat_on = false;
  const micros_t silent_at = b.now_us;
  while (b.s.terminal && b.now_us - silent_at < 1'000'000) b.tick();
  GV_CHECK(!b.s.terminal);
  GV_CHECK(b.now_us - silent_at <= static_cast<micros_t>(b.cfg.terminal_hold_us) + 13'000);
  GV_CHECK(b.now_us - silent_at >= static_cast<micros_t>(b.cfg.terminal_hold_us) - 13'000);
}

// The terminal threshold follows the vibration measured while ARMED: 1.5 N right after the tare,
// ~1.25 N on a rough airframe (0.6 N of vibration), down to ~2.5 x the peak on a quiet one
// (the bench's world: 0.3 N at 110 Hz at hover, a 0.03 kg arm: +-0.03 N of residual loads), never
// below 0.75 N, frozen in the rise. There a 1.1 N touch for 60 ms is caught (the normal 3 N
// path and the terminal path at its 1.5 N maximum miss it: the peak plus the median-filtered
// vibration stays below 1.5 N), and 20 s of the rise over the same airframe never close. (With
// the old 2 N logic default the floor was 0.5 N and the touch 0.9 N.)
void terminal_threshold_adapts_to_vibration(VectorCtx& ctx) {
  {
    Bench b(ctx);
    GV_CHECK(b.to_armed());
    GV_CHECK(b.s.terminal_threshold_n == b.cfg.terminal_threshold_n);
    TerminalTrace rough(99u, 0.6f, 0.2f);
    const micros_t t0 = b.now_us;
    while (b.now_us - t0 < 3'000'000) {
      b.force_n = rough.at(b.now_us - t0);
      b.tick();
    }
    // Rough: 1.5 x the ~0.83 N peak-to-peak of the median-filtered 0.6 N vibration = ~1.25 N,
    // under the 1.5 N maximum (with the old 2 N threshold it was clamped at 1 N).
    GV_CHECK(b.s.terminal_threshold_n >= 1.0f);
    GV_CHECK(b.s.terminal_threshold_n <= b.cfg.terminal_threshold_n);
  }
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    // A rise that starts at the tare keeps the 1.5 N maximum: the 1.1 N touch is missed.
    Bench b(ctx);
    GV_CHECK(b.to_armed());
    b.set_hb_flags(kHeartbeatTerminalRise);
    TerminalTrace quiet(seed * 4099u, 0.3f, 0.03f, 110.0f);
    const micros_t t0 = b.now_us;
    const micros_t touch_at = t0 + 1'000'000 + 3'000 * seed;
    while (b.now_us - t0 < 1'300'000) {
      float f = quiet.at(b.now_us - t0);
      if (b.now_us >= touch_at && b.now_us < touch_at + 60'000) {
        f += 1.1f * std::sin(3.14159265f * static_cast<float>(b.now_us - touch_at) / 60'000.0f);
      }
      b.force_n = f;
      b.tick();
    }
    GV_CHECK(b.s.terminal_threshold_n == b.cfg.terminal_threshold_n);
    GV_CHECK(b.log.count(EventType::kContact) == 0);
  }
  for (int with_flag = 0; with_flag <= 1; ++with_flag) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
      Bench b(ctx);
      GV_CHECK(b.to_armed());
      TerminalTrace quiet(seed * 4099u, 0.3f, 0.03f, 110.0f);
      const micros_t t0 = b.now_us;
      while (b.now_us - t0 < 3'000'000) {  // hover and approach before the rise
        b.force_n = quiet.at(b.now_us - t0);
        b.tick();
      }
      const float th = b.s.terminal_threshold_n;
      GV_CHECK(th < 0.9f);
      GV_CHECK(th >= b.cfg.terminal_threshold_min_n);
      if (with_flag == 1) b.set_hb_flags(kHeartbeatTerminalRise);
      const micros_t rise_at = b.now_us;
      const micros_t touch_at = rise_at + 20'000'000 + 3'000 * seed;
      while (b.now_us - rise_at < 20'300'000 && b.s.state == State::kArmed) {
        float f = quiet.at(b.now_us - t0);
        if (b.now_us >= touch_at && b.now_us < touch_at + 60'000) {
          f += 1.1f * std::sin(3.14159265f * static_cast<float>(b.now_us - touch_at) / 60'000.0f);
        }
        b.force_n = f;
        b.tick();
        if (b.now_us < touch_at) GV_CHECK(b.log.count(EventType::kContact) == 0);
      }
      if (with_flag == 0) {
        GV_CHECK(b.log.count(EventType::kContact) == 0);
      } else {
        GV_CHECK(b.s.terminal_threshold_n == th);  // frozen in the rise
        const Event* c = b.log.find(EventType::kContact);
        GV_CHECK(c != nullptr);
        GV_CHECK(c->t_us >= touch_at);
        GV_CHECK(c->t_us - touch_at <= 60'000 + 12'500);
      }
    }
  }
}

// Closed: the bar or nothing (docs/gate.md). A bar pressing the floor or hanging in the closed
// gate is a load: REOPEN_EMPTY is refused (the invariant: a closed gate with the bar is never
// opened in flight); only after empty_quiet_us with nothing on the gauge is the gate closed
// empty, and then only the configuration hash opens it (-> OPEN, re-armable).
void closed_bar_or_nothing(VectorCtx& ctx) {
  Bench b(ctx);
  GV_CHECK(b.to_armed());
  b.run_ms(200);
  const Command reopen{CommandType::kReopenEmpty, kHash};
  b.tick(reopen);  // ARMED: wrong state
  GV_CHECK(b.log.last(EventType::kCmdReject)->reason == RejectReason::kWrongState);
  b.force_n = 6.0f;  // the bar on the floor: contact, close
  b.run_ms(200);
  GV_CHECK(b.s.state == State::kClosed);
  b.run_ms(1'000);  // the bar pushed into the floor: a load, not hanging
  GV_CHECK(!b.s.hanging);
  GV_CHECK(!b.s.closed_empty);
  b.tick(reopen);
  GV_CHECK(b.log.last(EventType::kCmdReject)->reason == RejectReason::kLoadSensed);
  GV_CHECK(b.s.state == State::kClosed);
  // The follower's thrust goes down: the bar holds the gate up (-2.4 N, 15 % of 16 N).
  b.force_n = -2.4f;
  int ms = 0;
  while (!b.s.hanging && ms < 200) {
    b.tick();
    ++ms;
  }
  GV_CHECK(b.s.hanging);
  // Median (1 sample) + debounce (4 samples) at 80 Hz.
  GV_CHECK(ms <= 5 * 13 + 2);
  b.run_ms(500);
  GV_CHECK(b.s.hanging);
  b.tick(reopen);
  GV_CHECK(b.log.last(EventType::kCmdReject)->reason == RejectReason::kLoadSensed);
  GV_CHECK(b.s.state == State::kClosed);
  GV_CHECK(b.out.servo_pulse_us == b.cfg.servo_closed_us);
  // A lighter pull (0.6 N) is below the hanging threshold but a load below 1 N is not
  // "nothing" for long: once the gauge reads nothing for empty_quiet_us the gate is empty.
  b.force_n = 0.0f;
  b.run_ms(100);
  GV_CHECK(!b.s.hanging);
  GV_CHECK(!b.s.closed_empty);  // quiet for 0.1 s only
  b.tick(reopen);
  GV_CHECK(b.log.last(EventType::kCmdReject)->reason == RejectReason::kLoadSensed);
  b.run_ms(300);
  GV_CHECK(b.s.closed_empty);
  b.tick(Command{CommandType::kReopenEmpty, kHash + 1u});
  GV_CHECK(b.log.last(EventType::kCmdReject)->reason == RejectReason::kHashMismatch);
  GV_CHECK(b.s.state == State::kClosed);
  const int acks = b.log.count(EventType::kCmdAck);
  b.tick(reopen);
  GV_CHECK(b.log.count(EventType::kCmdAck) == acks + 1);
  GV_CHECK(b.s.state == State::kOpen);
  GV_CHECK(b.out.servo_pulse_us == b.cfg.servo_open_us);
  GV_CHECK(!b.out.latch_closed);
  GV_CHECK(!b.s.closed_empty);
  b.tick(Command{CommandType::kArm, kHash});  // re-armed for the next attempt
  GV_CHECK(b.s.state == State::kArmed);
  b.tick(reopen);  // never from ARMED
  GV_CHECK(b.log.last(EventType::kCmdReject)->reason == RejectReason::kWrongState);
}

// The closed, empty gate in hover reads the airframe's vibration (0.6 N at 150 Hz, the rough
// trace) and the count jitter: closed empty after empty_quiet_us, never hanging; a gauge that
// stops sampling (disconnected) cannot rule a load out: refused.
void closed_empty_under_vibration(VectorCtx& ctx) {
  Bench b(ctx);
  GV_CHECK(b.to_armed());
  b.tick(Command{CommandType::kManualClose, 0});
  b.run_ms(150);
  GV_CHECK(b.s.state == State::kClosed);
  bool ever_hanging = false;
  for (int k = 0; k < 1'000; ++k) {
    b.force_n = 0.6f * std::sin(2.0f * 3.14159265f * 150.0f * static_cast<float>(k) * 1e-3f);
    b.tick();
    ever_hanging = ever_hanging || b.s.hanging;
  }
  GV_CHECK(!ever_hanging);
  GV_CHECK(b.s.closed_empty);
  b.sensor_connected = false;
  b.run_ms(250);  // > disconnect_timeout_us
  GV_CHECK(!b.s.closed_empty);
  b.tick(Command{CommandType::kReopenEmpty, kHash});
  GV_CHECK(b.log.last(EventType::kCmdReject)->reason == RejectReason::kLoadSensed);
  GV_CHECK(b.s.servo_closed);
}

// ARMED without a heartbeat for heartbeat_disarm_us (3 s) goes back to OPEN (a pinch on the
// ground after a companion crash); a heartbeat keeps it armed; a closed gate stays closed.
void heartbeat_loss_disarms_after_timeout(VectorCtx& ctx) {
  Bench b(ctx);
  GV_CHECK(b.to_armed());
  b.run_ms(10'000);  // heartbeats at 10 Hz: armed
  GV_CHECK(b.s.state == State::kArmed);
  b.heartbeat_on = false;
  b.run_ms(2'900);
  GV_CHECK(b.s.state == State::kArmed);
  GV_CHECK((b.s.faults & fault::kHeartbeatLost) != 0);
  b.run_ms(200);
  GV_CHECK(b.s.state == State::kOpen);
  GV_CHECK(b.s.heartbeat_disarms == 1);
  GV_CHECK(b.out.servo_pulse_us == b.cfg.servo_open_us);
  // Open stays open: a 6 N push without the armed state closes nothing.
  b.force_n = 6.0f;
  b.run_ms(300);
  GV_CHECK(b.s.state == State::kOpen);
  GV_CHECK(b.log.count(EventType::kContact) == 0);
  b.force_n = 0.0f;
  b.heartbeat_on = true;
  b.run_ms(300);
  b.tick(Command{CommandType::kArm, kHash});
  GV_CHECK(b.s.state == State::kArmed);
  b.tick(Command{CommandType::kManualClose, 0});
  b.run_ms(150);
  GV_CHECK(b.s.state == State::kClosed);
  b.heartbeat_on = false;
  b.run_ms(10'000);
  GV_CHECK(b.s.state == State::kClosed);
  GV_CHECK(b.out.servo_pulse_us == b.cfg.servo_closed_us);
}

}  // namespace

const Vector kVectors[] = {
    {"config_defaults_are_the_flown_ones", config_defaults_are_the_flown_ones},
    {"boot_self_test_open", boot_self_test_open},
    {"self_test_10hz_is_too_slow", self_test_10hz_is_too_slow},
    {"self_test_no_data_ready_is_disconnected", self_test_no_data_ready_is_disconnected},
    {"self_test_servo_feedback_checked", self_test_servo_feedback_checked},
    {"boot_latched_resumes_closed", boot_latched_resumes_closed},
    {"arm_quotes_hash_and_tares", arm_quotes_hash_and_tares},
    {"arm_refused_on_sensor_fault", arm_refused_on_sensor_fault},
    {"contact_closes_in_same_iteration", contact_closes_in_same_iteration},
    {"single_spike_does_not_close", single_spike_does_not_close},
    {"heartbeat_loss_reported_never_moves_servo", heartbeat_loss_reported_never_moves_servo},
    {"release_needs_code_and_phase", release_needs_code_and_phase},
    {"sensor_stuck_saturated_disconnected", sensor_stuck_saturated_disconnected},
    {"servo_feedback_and_position_fault", servo_feedback_and_position_fault},
    {"latch_switch_confirms", latch_switch_confirms},
    {"bus_off_counted_never_moves", bus_off_counted_never_moves},
    {"calibrate_with_known_mass", calibrate_with_known_mass},
    {"manual_close_and_wrong_states", manual_close_and_wrong_states},
    {"time_beyond_32_bits", time_beyond_32_bits},
    {"no_false_close_hx711", no_false_close_hx711},
    {"no_false_close_fast_adc", no_false_close_fast_adc},
    {"terminal_slow_ramp_detected", terminal_slow_ramp_detected},
    {"terminal_light_touch_detected", terminal_light_touch_detected},
    {"terminal_no_false_close", terminal_no_false_close},
    {"terminal_mode_ends_with_flag_or_heartbeat", terminal_mode_ends_with_flag_or_heartbeat},
    {"terminal_threshold_adapts_to_vibration", terminal_threshold_adapts_to_vibration},
    {"closed_bar_or_nothing", closed_bar_or_nothing},
    {"closed_empty_under_vibration", closed_empty_under_vibration},
    {"heartbeat_loss_disarms_after_timeout", heartbeat_loss_disarms_after_timeout},
};
const std::size_t kNumVectors = sizeof(kVectors) / sizeof(kVectors[0]);

}  // namespace airdock::gate::vectors
