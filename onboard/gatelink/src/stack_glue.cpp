// SPDX-License-Identifier: MIT
#include "gatelink/stack_glue.hpp"

namespace airdock::gatelink {

void StackGlue::on_frame(const gatecan::CanFrame& f, micros_t rx_us) {
  RxItem item;
  item.kind = RxItem::Kind::Frame;
  item.frame = f;
  item.rx_time_us = rx_us;
  link_.on_rx(item);
  if (link_.status_count() != status_seen_) count_status();
  news_ = true;
}

void StackGlue::count_status() {
  status_seen_ = link_.status_count();
  const auto& st = link_.status();
  const bool closed = st.state == gatecan::GateState::Closed;
  auto flag = [&](gatecan::StatusFlag b) {
    return closed && (st.flags & (1u << static_cast<unsigned>(b))) != 0;
  };
  auto run = [](int& n, bool on) { n = on ? (n < 1000 ? n + 1 : n) : 0; };
  run(latch_frames_, flag(gatecan::StatusFlag::LatchSwitchClosed));
  run(hanging_frames_, flag(gatecan::StatusFlag::HangingLoad));
  run(empty_frames_, flag(gatecan::StatusFlag::ClosedEmpty));
}

void StackGlue::step(micros_t now_us, core::DockingStack& stack) {
  LinkEvent ev;
  while (link_.pop_event(ev)) {
    if (ev.kind != LinkEvent::Kind::Gate) continue;
    const auto& g = ev.gate_event;
    const auto arm = static_cast<std::uint8_t>(gatecan::Command::Arm);
    switch (g.event) {
      case gatecan::Event::Contact:
        events_ |= core::kGateEvContact;
        break;
      case gatecan::Event::Closed:
        events_ |= core::kGateEvClosed;
        closed_latency_s_ = static_cast<double>(g.value) * 1e-6;
        break;
      case gatecan::Event::LatchConfirmed:
        events_ |= core::kGateEvLatchConfirmed;
        break;
      case gatecan::Event::Fault:
        events_ |= core::kGateEvFault;
        break;
      case gatecan::Event::CommandAck:
        if (g.detail == arm) events_ |= core::kGateEvArmAck;
        break;
      case gatecan::Event::CommandReject:
        if (g.detail == arm) events_ |= core::kGateEvArmRejected;
        break;
      default:
        break;
    }
  }
  if (news_ && link_.have_status()) {
    core::GateInput in;
    in.t_us = link_.status_rx_us();
    in.state = core::gate_state_from_wire(link_.status().state);
    state_ = in.state;
    in.events = events_;
    // The gate leaves SELF_TEST for OPEN only when its self-test passed (docs/gate.md).
    in.self_test_ok = in.state == core::GateState::kOpen || in.state == core::GateState::kArmed ||
                      in.state == core::GateState::kClosing || in.state == core::GateState::kClosed;
    const auto h = link_.config_hash_ok();
    in.config_hash_ok = h.has_value() && *h;
    const bool closed = in.state == core::GateState::kClosed;
    in.hanging_load = !closed               ? core::HangingLoad::kUnknown
                      : hanging_frames_ > 0 ? core::HangingLoad::kYes
                                            : core::HangingLoad::kNo;
    in.latch_frames = latch_frames_;
    in.hanging_frames = hanging_frames_;
    in.empty_frames = empty_frames_;
    self_test_ok_ = in.self_test_ok;
    hash_ok_ = in.config_hash_ok;
    stack.on_gate(in);
    last_in_ = in;
    events_ = 0;
    news_ = false;
  }
  configure(now_us);
}

void StackGlue::configure(micros_t now_us) {
  if (config_step_ < 0 || config_step_ == kConfigDone || !link_.have_status()) return;
  if (config_step_ == 4) {
    // The hash page (GateInfo ConfigHash) after RequestInfo; a lost page is asked for again.
    if (link_.config_hash_ok().has_value()) {
      config_step_ = kConfigDone;
    } else if (info_sent_us_ == INT64_MIN || now_us - info_sent_us_ >= kInfoRetryUs) {
      link_.command(gatecan::Command::RequestInfo, 0, now_us);
      info_sent_us_ = now_us;
    }
    return;
  }
  const auto& pr = link_.param_result();
  if (pr.state == ParamResult::State::Pending) return;
  // Steps 0/2 are the servo feedback, 1/3 the latch switch.
  auto index = [](int step) {
    return static_cast<std::uint8_t>(step % 2 == 0 ? gatecan::ParamIndex::ServoFeedbackFitted
                                                   : gatecan::ParamIndex::LatchSwitchFitted);
  };
  auto wanted = [&](int step) -> std::int32_t {
    return step % 2 == 0 ? (hw_.servo_feedback_fitted ? 1 : 0) : (hw_.latch_switch_fitted ? 1 : 0);
  };
  if (issued_) {  // the answer to our last request (the link retried it meanwhile)
    issued_ = false;
    if (pr.state == ParamResult::State::Done && pr.index == index(config_step_)) {
      const bool reading = config_step_ >= 2;
      // A read-back of another value than written: write it again.
      config_step_ =
          (!reading || pr.value == wanted(config_step_)) ? config_step_ + 1 : config_step_ - 2;
      if (config_step_ == 4) {
        info_sent_us_ = INT64_MIN;
        return;
      }
    } else if (++config_failures_ > kMaxConfigFailures) {
      config_step_ = -1;  // the stack's preflight then sees a configuration hash mismatch
      return;
    }
  }
  // Parameters are writable only while the gate is OPEN (after its self-test).
  if (link_.status().state != gatecan::GateState::Open) return;
  const bool read = config_step_ >= 2;
  const auto ok = read ? link_.request_param_get(index(config_step_), now_us)
                       : link_.request_param_set(index(config_step_), wanted(config_step_), now_us);
  issued_ = ok.has_value();
}

void StackGlue::command(micros_t now_us, core::GateCommand c, core::MissionPhase phase,
                        bool terminal_rise) {
  link_.set_phase(core::mission_phase_to_wire(phase), core::heartbeat_flags(terminal_rise));
  if (c == core::GateCommand::kNone) {
    last_cmd_ = c;
    return;
  }
  if (c == last_cmd_ && now_us - last_cmd_us_ < 200'000) return;
  last_cmd_ = c;
  last_cmd_us_ = now_us;
  switch (c) {
    case core::GateCommand::kArm:
      link_.arm(now_us);
      break;
    case core::GateCommand::kDisarmGate:
      link_.command(gatecan::Command::Disarm, 0, now_us);
      break;
    case core::GateCommand::kReopenEmpty:
      // Bound to the configuration like ARM; the gate refuses it while its gauge senses a load.
      link_.command(gatecan::Command::ReopenEmpty, link_.expected_hash(), now_us);
      break;
    default:
      break;  // kRelease is never sent in flight
  }
}

void StackGlue::poll(micros_t now_us, std::vector<gatecan::CanFrame>& out) {
  gatecan::CanFrame buf[16];
  const std::size_t n = link_.poll(now_us, buf, 16);
  out.insert(out.end(), buf, buf + n);
}

}  // namespace airdock::gatelink
