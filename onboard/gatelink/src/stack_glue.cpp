// SPDX-License-Identifier: MIT
#include "gatelink/stack_glue.hpp"

namespace airdock::gatelink {

void StackGlue::on_frame(const gatecan::CanFrame& f, micros_t rx_us) {
  RxItem item;
  item.kind = RxItem::Kind::Frame;
  item.frame = f;
  item.rx_time_us = rx_us;
  link_.on_rx(item);
  news_ = true;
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
    self_test_ok_ = in.self_test_ok;
    hash_ok_ = in.config_hash_ok;
    stack.on_gate(in);
    events_ = 0;
    news_ = false;
  }
  // Parameters are writable only while the gate is OPEN (after its self-test).
  if (config_step_ >= 0 && config_step_ < 2 && link_.have_status() &&
      link_.status().state == gatecan::GateState::Open) {
    const auto& pr = link_.param_result();
    const auto idx = config_step_ == 0 ? gatecan::ParamIndex::ServoFeedbackFitted
                                       : gatecan::ParamIndex::LatchSwitchFitted;
    const std::int32_t value =
        config_step_ == 0 ? (hw_.servo_feedback_fitted ? 1 : 0) : (hw_.latch_switch_fitted ? 1 : 0);
    if (pr.state == ParamResult::State::Done && pr.index == static_cast<std::uint8_t>(idx)) {
      ++config_step_;
      if (config_step_ == 2) link_.command(gatecan::Command::RequestInfo, 0, now_us);
    } else if (pr.state != ParamResult::State::Pending) {
      if (pr.state == ParamResult::State::Failed && ++config_failures_ > 10) {
        config_step_ = -1;  // the stack's preflight then sees a configuration hash mismatch
      } else {
        (void)link_.request_param_set(static_cast<std::uint8_t>(idx), value, now_us);
      }
    }
  }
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
