// SPDX-License-Identifier: MIT
#include "gate/node.hpp"

namespace airdock::gate {

namespace gc = airdock::gatecan;
using gc::ParamIndex;

static_assert(kHeartbeatTerminalRise ==
                  1u << static_cast<unsigned>(gc::HeartbeatFlag::TerminalRise),
              "the logic's terminal-rise bit is the wire's");

void config_from_params(const gc::ParamValues& p, Config& c) {
  // Every conversion is the one gate::Config's defaults use (gate/param_map.hpp).
  c.threshold_n = param_map::threshold_n(p.get(ParamIndex::ContactThreshold_mN));
  c.debounce_samples = static_cast<std::uint8_t>(p.get(ParamIndex::DebounceSamples));
  c.terminal_threshold_n = param_map::terminal_threshold_max_n(c.threshold_n);
  c.terminal_threshold_min_n = param_map::terminal_threshold_min_n(c.threshold_n);
  c.filter.baseline_tau_s = param_map::baseline_tau_s(p.get(ParamIndex::FilterCutoff_dHz));
  c.filter.freeze_above_n = c.threshold_n;
  c.servo_open_us = static_cast<std::uint16_t>(p.get(ParamIndex::ServoOpenPulse_us));
  c.servo_closed_us = static_cast<std::uint16_t>(p.get(ParamIndex::ServoClosedPulse_us));
  c.servo_period_us = param_map::servo_period_us(p.get(ParamIndex::ServoRate_Hz));
  c.travel_deg = param_map::travel_deg(p.get(ParamIndex::TravelAngle_cdeg));
  c.travel_time_us = static_cast<std::uint32_t>(p.get(ParamIndex::TravelTime_us));
  c.heartbeat_timeout_us =
      static_cast<std::uint32_t>(p.get(ParamIndex::HeartbeatTimeout_ms)) * 1000u;
  c.scale_n_per_count = param_map::scale_n_per_count(p.get(ParamIndex::CalScale_nN_per_count));
  c.offset_counts = p.get(ParamIndex::CalOffset_counts);
  if (p.get(ParamIndex::LoadCellKind) == 0) {
    c.counts_min = -0x800000;  // HX711: 24-bit two's complement rails
    c.counts_max = 0x7FFFFF;
  } else {
    c.counts_min = 0;  // 12-bit ADC rails
    c.counts_max = 4095;
  }
  c.min_sample_rate_hz = static_cast<float>(p.get(ParamIndex::MinSampleRate_Hz));
  c.config_hash = gc::config_hash(p);
  c.release_code = gc::release_code(c.config_hash);
  c.release_phase_mask = 1u << static_cast<unsigned>(gc::MissionPhase::Ground);
}

namespace {

gc::GateState wire_state(State s) {
  switch (s) {
    case State::kBoot:
      return gc::GateState::Boot;
    case State::kSelfTest:
      return gc::GateState::SelfTest;
    case State::kOpen:
      return gc::GateState::Open;
    case State::kArmed:
      return gc::GateState::Armed;
    case State::kClosing:
      return gc::GateState::Closing;
    case State::kClosed:
      return gc::GateState::Closed;
    case State::kFault:
    case State::kCount:
      break;
  }
  return gc::GateState::Fault;
}

gc::Command wire_command(CommandType t) {
  switch (t) {
    case CommandType::kArm:
      return gc::Command::Arm;
    case CommandType::kDisarm:
      return gc::Command::Disarm;
    case CommandType::kTare:
      return gc::Command::Tare;
    case CommandType::kManualClose:
      return gc::Command::ManualClose;
    case CommandType::kRelease:
      return gc::Command::Release;
    case CommandType::kSelfTest:
      return gc::Command::SelfTest;
    case CommandType::kCalibrate:
      return gc::Command::Calibrate;
    case CommandType::kClearFault:
      return gc::Command::ClearFault;
    case CommandType::kReopenEmpty:
      return gc::Command::ReopenEmpty;
    case CommandType::kNone:
    case CommandType::kCount:
      break;
  }
  return gc::Command::Count;
}

CommandType logic_command(gc::Command c) {
  switch (c) {
    case gc::Command::Arm:
      return CommandType::kArm;
    case gc::Command::Disarm:
      return CommandType::kDisarm;
    case gc::Command::Tare:
      return CommandType::kTare;
    case gc::Command::ManualClose:
      return CommandType::kManualClose;
    case gc::Command::Release:
      return CommandType::kRelease;
    case gc::Command::SelfTest:
      return CommandType::kSelfTest;
    case gc::Command::Calibrate:
      return CommandType::kCalibrate;
    case gc::Command::ClearFault:
      return CommandType::kClearFault;
    case gc::Command::ReopenEmpty:
      return CommandType::kReopenEmpty;
    case gc::Command::RequestInfo:
    case gc::Command::Count:
      break;
  }
  return CommandType::kNone;
}

gc::RejectReason wire_reason(RejectReason r) {
  switch (r) {
    case RejectReason::kWrongState:
      return gc::RejectReason::WrongState;
    case RejectReason::kHashMismatch:
      return gc::RejectReason::HashMismatch;
    case RejectReason::kSensorFault:
      return gc::RejectReason::SensorFault;
    case RejectReason::kBadConfirmation:
      return gc::RejectReason::BadConfirmation;
    case RejectReason::kPhaseNotAllowed:
      return gc::RejectReason::PhaseForbids;
    case RejectReason::kNotEnoughSamples:  // tare impossible yet: a sensor condition
      return gc::RejectReason::SensorFault;
    case RejectReason::kLoadSensed:
      return gc::RejectReason::LoadSensed;
    case RejectReason::kBadArgument:
    case RejectReason::kNone:
    case RejectReason::kCount:
      break;
  }
  return gc::RejectReason::BadArgument;
}

std::int16_t clamp_cn(float f_n) {
  float cn = f_n * 100.0f;
  if (cn > 32767.0f) cn = 32767.0f;
  if (cn < -32768.0f) cn = -32768.0f;
  return static_cast<std::int16_t>(cn);
}

}  // namespace

GateNode::GateNode(hal::Hal& hal, const NodeOptions& opt) : hal_(hal), opt_(opt) {
  params_ = gc::default_params();
  gc::ParamValues stored{};
  if (hal_.params_load(stored)) {
    if (gc::params_valid(stored)) {
      params_ = stored;
    } else {
      s_.faults |= fault::kConfigInvalid;  // reported; the defaults are in force
    }
  }
  apply_params();
}

void GateNode::apply_params() {
  config_from_params(params_, cfg_);
}

void GateNode::send(const gc::CanFrame& f) {
  if (txq_count_ == 0 && hal_.can_send(f)) return;
  if (txq_count_ == kTxQueue) {
    gc::saturating_increment(counters_.tx_dropped);
    return;
  }
  txq_[(txq_head_ + txq_count_) % kTxQueue] = f;
  ++txq_count_;
}

void GateNode::flush_tx() {
  while (txq_count_ != 0 && hal_.can_send(txq_[txq_head_])) {
    txq_head_ = static_cast<std::uint8_t>((txq_head_ + 1) % kTxQueue);
    --txq_count_;
  }
}

void GateNode::send_event(gc::Event e, std::uint8_t detail, std::uint32_t value) {
  send_msg(gc::GateEvent{e, detail, value});
}

void GateNode::send_info_pages() {
  send_msg(gc::GateInfo{gc::InfoPage::Version, opt_.fw_version,
                        static_cast<std::uint8_t>((gc::kProtocolMajor << 4) | gc::kProtocolMinor)});
  send_msg(gc::GateInfo{gc::InfoPage::BuildId, opt_.build_id,
                        static_cast<std::uint8_t>(opt_.bench_build ? 1 : 0)});
  send_msg(gc::GateInfo{gc::InfoPage::BootCount, opt_.boot_count, 0});
  send_msg(gc::GateInfo{gc::InfoPage::ResetCause, opt_.reset_cause, 0});
  send_msg(gc::GateInfo{gc::InfoPage::ConfigHash, cfg_.config_hash, 0});
  send_msg(gc::GateInfo{gc::InfoPage::Clock, opt_.sysclk_hz,
                        static_cast<std::uint8_t>(opt_.clock_fallback ? 1 : 0)});
}

void GateNode::handle_command(const gc::GateCommand& c) {
  if (c.command == gc::Command::RequestInfo) {
    send_info_ = true;
    send_event(gc::Event::CommandAck, static_cast<std::uint8_t>(c.command), c.arg);
    return;
  }
  const CommandType t = logic_command(c.command);
  if (q_count_ == 4) {
    gc::saturating_increment(counters_.commands_queued_dropped);
    return;
  }
  queue_[(q_head_ + q_count_) % 4] = Command{t, c.arg};
  ++q_count_;
}

void GateNode::handle_param_get(const gc::ParamGet& m) {
  gc::ParamAck a{m.index, gc::ParamStatus::Ok, static_cast<std::uint8_t>(m.sequence & 0xFu), 0};
  if (gc::find_param(m.index) == nullptr) {
    a.status = gc::ParamStatus::UnknownIndex;
  } else {
    a.value = params_.v[m.index];
  }
  send_msg(a);
}

void GateNode::handle_param_set(const gc::ParamSet& m) {
  gc::ParamAck a{m.index, gc::ParamStatus::Ok, static_cast<std::uint8_t>(m.freshness & 0xFu), 0};
  const gc::ParamDef* def = gc::find_param(m.index);
  if (def == nullptr) {
    a.status = gc::ParamStatus::UnknownIndex;
  } else if (!config_writable(s_)) {
    a.status = gc::ParamStatus::NotWhileArmed;
    a.value = params_.v[m.index];
  } else if (m.value < def->min || m.value > def->max) {
    a.status = gc::ParamStatus::OutOfRange;
    a.value = params_.v[m.index];
  } else {
    gc::ParamValues next = params_;
    next.v[m.index] = m.value;
    if (hal_.params_store(next)) {
      params_ = next;
      apply_params();
    } else {
      a.status = gc::ParamStatus::FlashError;
      s_.faults |= fault::kFlash;
      gc::saturating_increment(counters_.flash_errors);
    }
    a.value = params_.v[m.index];
  }
  send_msg(a);
}

void GateNode::receive_frames(Inputs& in) {
  gc::CanFrame f;
  for (int i = 0; i < kMaxRxPerIteration && hal_.can_receive(f); ++i) {
    // Request frames are judged against this clock (freshness window, docs/protocol.md).
    if (rx_.accept(f, now_us_) != gc::Verdict::Accepted) continue;  // counted by the Receiver
    const gc::Freshness fresh = gc::Freshness::at(now32_);
    switch (static_cast<gc::MsgId>(f.id)) {
      case gc::MsgId::GateCommand:
        if (auto m = gc::decode<gc::GateCommand>(f, fresh)) handle_command(*m);
        break;
      case gc::MsgId::OnboardHeartbeat:
        if (auto m = gc::decode<gc::OnboardHeartbeat>(f)) {
          in.heartbeat = true;
          in.mission_phase = static_cast<std::uint8_t>(m->phase);
          in.heartbeat_flags = m->flags;
        }
        break;
      case gc::MsgId::ParamSet:
        if (auto m = gc::decode<gc::ParamSet>(f, fresh)) handle_param_set(*m);
        break;
      case gc::MsgId::ParamGet:
        if (auto m = gc::decode<gc::ParamGet>(f)) handle_param_get(*m);
        break;
      case gc::MsgId::BenchLoadCell:
        if (auto m = gc::decode<gc::BenchLoadCell>(f)) {
          if (opt_.bench_build) {
            bench_sample_ = true;
            bench_counts_ = m->raw_counts;
          } else {
            // The flight build never takes a load-cell value from the bus.
            gc::saturating_increment(counters_.bench_frames_refused);
            send_event(gc::Event::CommandReject, 0,
                       static_cast<std::uint32_t>(gc::RejectReason::NotBenchBuild));
          }
        }
        break;
      default:
        break;  // G2O IDs are UnknownId verdicts already
    }
  }
}

void GateNode::send_events(const Outputs& o) {
  const std::uint32_t t32 = now32_;
  for (std::uint8_t i = 0; i < o.n_events; ++i) {
    const Event& e = o.events[i];
    const auto ev_t32 = static_cast<std::uint32_t>(e.t_us);  // low 32 bits = the gate clock
    switch (e.type) {
      case EventType::kContact:
        send_event(gc::Event::Contact, 0, ev_t32);
        break;
      case EventType::kClosed:
        send_event(gc::Event::Closed, 0, static_cast<std::uint32_t>(e.value));
        break;
      case EventType::kLatchConfirmed:
        send_event(gc::Event::LatchConfirmed, 0, ev_t32);
        break;
      case EventType::kFault:  // sent per bit by iterate(), which also sees node-raised bits
        break;
      case EventType::kCmdAck:
        send_event(gc::Event::CommandAck, static_cast<std::uint8_t>(wire_command(e.cmd)),
                   current_arg_);
        break;
      case EventType::kCmdReject:
        send_event(gc::Event::CommandReject, static_cast<std::uint8_t>(wire_command(e.cmd)),
                   static_cast<std::uint32_t>(wire_reason(e.reason)));
        break;
      case EventType::kHeartbeatLost:
        send_event(gc::Event::HeartbeatLost, 0, t32);
        break;
      case EventType::kHeartbeatRestored:
        send_event(gc::Event::HeartbeatRestored, 0, t32);
        break;
      case EventType::kReleased:
        send_event(gc::Event::Released, 0, t32);
        break;
      case EventType::kStateChange:
      case EventType::kNone:
      case EventType::kCount:
        break;
    }
  }
}

void GateNode::send_periodic() {
  if (now_us_ >= next_status_us_) {
    next_status_us_ = now_us_ + kStatusPeriodUs;
    std::uint8_t flags = 0;
    bool latch = false;
    if (params_.get(ParamIndex::LatchSwitchFitted) != 0 && hal_.latch_switch(latch) && latch) {
      flags |= 1u << static_cast<unsigned>(gc::StatusFlag::LatchSwitchClosed);
    }
    const bool at_target =
        s_.state == State::kClosed || s_.state == State::kOpen || s_.state == State::kArmed;
    if (at_target) flags |= 1u << static_cast<unsigned>(gc::StatusFlag::ServoAtTarget);
    if ((s_.faults & fault::kHeartbeatLost) == 0 && s_.heartbeat_seen) {
      flags |= 1u << static_cast<unsigned>(gc::StatusFlag::HeartbeatOk);
    }
    if (params_.get(ParamIndex::CalScale_nN_per_count) !=
        gc::default_params().get(ParamIndex::CalScale_nN_per_count)) {
      flags |= 1u << static_cast<unsigned>(gc::StatusFlag::Calibrated);
    }
    if (opt_.bench_build) flags |= 1u << static_cast<unsigned>(gc::StatusFlag::BenchBuild);
    if (resumed_closed_) flags |= 1u << static_cast<unsigned>(gc::StatusFlag::ResumedClosed);
    if (s_.hanging) flags |= 1u << static_cast<unsigned>(gc::StatusFlag::HangingLoad);
    if (s_.closed_empty) flags |= 1u << static_cast<unsigned>(gc::StatusFlag::ClosedEmpty);
    // Servo angle: commanded end (no model on the MCU); feedback when fitted.
    float deg = s_.servo_closed ? cfg_.travel_deg : 0.0f;
    float fb = 0.0f;
    if (params_.get(ParamIndex::ServoFeedbackFitted) != 0 && hal_.servo_feedback_deg(fb)) deg = fb;
    float half = deg * 2.0f;
    if (half < 0.0f) half = 0.0f;
    if (half > 255.0f) half = 255.0f;
    send_msg(gc::GateStatus{wire_state(s_.state), flags,
                            static_cast<std::uint8_t>(s_.faults & 0xFFu), clamp_cn(s_.filtered_n),
                            static_cast<std::uint8_t>(half)});
    send_msg(gc::GateTime{now32_, loop_max_us_});
    loop_max_us_ = 0;
  }
  if (now_us_ >= next_counters_us_) {
    next_counters_us_ = now_us_ + kCountersPeriodUs;
    const auto idx = static_cast<gc::CounterIndex>(counter_index_);
    std::uint32_t v = 0;
    switch (idx) {
      case gc::CounterIndex::BusErrors:
        v = last_bus_errors_;
        break;
      case gc::CounterIndex::BusOffEvents:
        v = s_.bus_off_count;
        break;
      case gc::CounterIndex::TxDropped:
        v = counters_.tx_dropped;
        break;
      case gc::CounterIndex::Resets:
        v = opt_.boot_count;
        break;
      case gc::CounterIndex::WatchdogResets:
        v = (opt_.reset_cause & static_cast<std::uint32_t>(gc::ResetCause::IndependentWatchdog))
                ? 1u
                : 0u;
        break;
      case gc::CounterIndex::HeartbeatLosses:
        v = s_.heartbeat_losses;
        break;
      case gc::CounterIndex::LoopOverruns:
        v = counters_.loop_overruns;
        break;
      default:
        v = rx_.counters().wire(idx);
        break;
    }
    send_msg(gc::GateCounters{idx, v});
    counter_index_ = static_cast<std::uint8_t>((counter_index_ + 1u) %
                                               static_cast<unsigned>(gc::CounterIndex::Count));
  }
}

void GateNode::iterate() {
  now32_ = hal_.now_us32();
  const std::uint32_t start32 = now32_;
  flush_tx();  // frames left from the last iteration go first
  // At boot every preset bit (e.g. ConfigInvalid from the constructor) is news.
  const std::uint16_t faults_before = booted_ ? s_.faults : std::uint16_t{0};
  now_us_ = clock_.extend(now32_);

  Inputs in{};
  in.now_us = now_us_;
  if (!booted_) {
    in.boot_latched_closed = hal_.backup_latched_closed();
    resumed_closed_ = in.boot_latched_closed;
    next_status_us_ = now_us_;
    next_counters_us_ = now_us_;
  }
  receive_frames(in);
  if (q_count_ > 0) {
    in.command = queue_[q_head_];
    current_arg_ = in.command.arg_u32;
    q_head_ = static_cast<std::uint8_t>((q_head_ + 1u) % 4u);
    --q_count_;
  }
  if (opt_.bench_build) {
    in.has_sample = bench_sample_;
    in.sample_counts = bench_counts_;
    bench_sample_ = false;
  } else {
    in.has_sample = hal_.loadcell_read(in.sample_counts);
  }
  if (params_.get(ParamIndex::ServoFeedbackFitted) != 0) {
    in.has_feedback = hal_.servo_feedback_deg(in.feedback_deg);
  }
  if (params_.get(ParamIndex::LatchSwitchFitted) != 0) {
    in.has_latch_switch = hal_.latch_switch(in.latch_switch_closed);
  }
  const hal::CanStatus cs = hal_.can_status();
  in.can_bus_off = cs.bus_off;
  // Nothing leaves while bus-off: the fault event goes out once the controller has recovered.
  if (cs.bus_off && !bus_off_pending_) {
    bus_off_pending_ = true;
    bus_off_t32_ = now32_;
  }
  if (cs.bus_off) {
    // Frames queued behind a bus-off would go out stale once it recovers: dropped, counted.
    for (; txq_count_ != 0; --txq_count_) gc::saturating_increment(counters_.tx_dropped);
    txq_head_ = 0;
  }
  last_bus_errors_ = cs.errors;
  in.driver_fault = hal_.driver_fault();

  if (!booted_) s_.tare_counts = cfg_.offset_counts;  // zero-load reading until the first tare
  const Outputs o = step(cfg_, s_, in);

  // Outputs, servo first: the closing pulse leaves in the iteration that detected contact.
  hal_.servo_set_pulse_us(o.servo_pulse_us);
  if (!latch_written_ || o.latch_closed != latch_value_) {
    hal_.backup_set_latched_closed(o.latch_closed);
    latch_written_ = true;
    latch_value_ = o.latch_closed;
  }
  if (o.store_calibration && config_writable(s_)) {
    gc::ParamValues next = params_;
    next.set(ParamIndex::CalScale_nN_per_count,
             static_cast<std::int32_t>(o.new_scale_n_per_count * 1.0e9f + 0.5f));
    next.set(ParamIndex::CalOffset_counts, o.new_offset_counts);
    if (gc::params_valid(next) && hal_.params_store(next)) {
      params_ = next;
      apply_params();
    } else {
      s_.faults |= fault::kFlash;
      gc::saturating_increment(counters_.flash_errors);
    }
  }
  if (!booted_) {
    send_event(gc::Event::Boot, 0, opt_.reset_cause);
    send_info_ = true;
    booted_ = true;
  }
  send_events(o);
  // Fault events: one per wire fault bit raised in this iteration.
  const auto raised = static_cast<std::uint16_t>(
      s_.faults & ~faults_before & (0xFFu & ~static_cast<unsigned>(fault::kCanBusOff)));
  if (bus_off_pending_ && !cs.bus_off) {
    bus_off_pending_ = false;
    send_event(gc::Event::Fault, static_cast<std::uint8_t>(gc::FaultBit::CanBusOff), bus_off_t32_);
  }
  for (unsigned bit = 0; bit < 8; ++bit) {
    if (raised & (1u << bit)) send_event(gc::Event::Fault, static_cast<std::uint8_t>(bit), now32_);
  }
  if (send_info_) {
    send_info_pages();
    send_info_ = false;
  }
  send_periodic();
  flush_tx();
  hal_.watchdog_kick();

  const std::uint32_t took = hal_.now_us32() - start32;
  if (took > loop_max_us_)
    loop_max_us_ = static_cast<std::uint16_t>(took > 0xFFFFu ? 0xFFFFu : took);
  if (took > kLoopPeriodUs) gc::saturating_increment(counters_.loop_overruns);
}

}  // namespace airdock::gate
