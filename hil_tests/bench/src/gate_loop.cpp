// SPDX-License-Identifier: MIT
#include "airdock/bench/gate_loop.hpp"

#include "airdock/core/gate_wire.hpp"
#include "gate/gate_host.hpp"
#include "gatelink/link.hpp"

namespace airdock::bench {

gate::host::GateHostOptions gate_host_options(const Scenario& s) {
  gate::host::GateHostOptions o;
  o.bench_build = false;  // the flight build: it refuses injected load-cell frames
  // The gate's default configuration (its default calibration matches this load cell):
  // HX711 at 80 Hz, 50 Hz analog servo at 0.08 s / 60 deg - the paper's class of hardware.
  o.hal.loadcell.kind = gate::host::LoadCellKind::kHx711_80Hz;
  // The world's strain gauge already carries vibration, manoeuvre loads and noise.
  o.hal.loadcell.vibration_n = 0.0f;
  o.hal.loadcell.noise_n = 0.0f;
  o.hal.loadcell.seed = static_cast<std::uint32_t>(s.seed);
  o.hal.servo_feedback = true;
  o.hal.latch_switch = true;
  // Gate clock 5 s before its 32-bit wrap, unrelated to the onboard clock's origin.
  o.start_us = (std::int64_t{1} << 32) - 5'000'000;
  return o;
}

double servo_closed_fraction(gate::host::GateHost& g) {
  const float travel = g.hal().servo.options().travel_deg;
  if (travel <= 0.0f) return 0.0;
  // Within half a degree of the end stop the arm is over the channel: closed.
  const float a = g.servo_angle_deg();
  return a >= travel - 0.5f ? 1.0 : static_cast<double>(a / travel);
}

bool apply_gate_fault(gate::host::GateHost& g, GateFault f) {
  switch (f) {
    case GateFault::kLoadCellDisconnected:
      g.hal().loadcell.set_connected(false);
      return false;
    case GateFault::kLoadCellStuck:
      g.hal().loadcell.set_stuck(true);
      return false;
    case GateFault::kGateSilent:
      return true;
    case GateFault::kNone:
      return false;
  }
  return false;
}

GateLoop::GateLoop(const Scenario& s, const CanPortConfig& can, world::Rng up_rng,
                   world::Rng down_rng)
    : host_(std::make_unique<gate::host::GateHost>(gate_host_options(s))),
      link_(std::make_unique<gatelink::GateLink>()),
      up_(can, up_rng),
      down_(can, down_rng),
      gate_offset_us_(gate_host_options(s).start_us),
      fault_(s.fault.gate),
      fault_us_(from_seconds(s.fault.time_s)) {}

GateLoop::~GateLoop() = default;

void GateLoop::step(micros_t t_us, const world::StrainGauge& /*gauge*/, double force_n) {
  if (!fault_applied_ && fault_ != GateFault::kNone && t_us >= fault_us_) {
    fault_applied_ = true;
    hung_ = apply_gate_fault(*host_, fault_);
  }
  if (hung_) return;  // the MCU hangs: no loop, no frames (its servo holds its position)
  host_->set_force_n(static_cast<float>(force_n));
  host_->run_until(t_us + gate_offset_us_);
  gatecan::CanFrame f;
  while (host_->pop_tx(f)) down_.send(f, t_us);
}

void GateLoop::deliver_to_stack(micros_t t_us, core::DockingStack& stack) {
  // Gate -> onboard.
  while (auto rx = down_.receive(t_us)) {
    gatelink::RxItem item;
    item.kind = gatelink::RxItem::Kind::Frame;
    item.frame = rx->first;
    item.rx_time_us = rx->second;
    link_->on_rx(item);
    news_ = true;
  }
  gatelink::LinkEvent ev;
  while (link_->pop_event(ev)) {
    if (ev.kind != gatelink::LinkEvent::Kind::Gate) continue;
    const auto& g = ev.gate_event;
    switch (g.event) {
      case gatecan::Event::Contact:
        events_ |= core::kGateEvContact;
        break;
      case gatecan::Event::Closed:
        events_ |= core::kGateEvClosed;
        reported_latency_s_ = static_cast<double>(g.value) * 1e-6;
        break;
      case gatecan::Event::LatchConfirmed:
        events_ |= core::kGateEvLatchConfirmed;
        break;
      case gatecan::Event::Fault:
        events_ |= core::kGateEvFault;
        break;
      case gatecan::Event::CommandAck:
        if (g.detail == static_cast<std::uint8_t>(gatecan::Command::Arm)) {
          events_ |= core::kGateEvArmAck;
        }
        break;
      case gatecan::Event::CommandReject:
        if (g.detail == static_cast<std::uint8_t>(gatecan::Command::Arm)) {
          events_ |= core::kGateEvArmRejected;
        }
        break;
      default:
        break;
    }
  }
  if (news_ && link_->have_status()) {
    core::GateInput in;
    in.t_us = link_->status_rx_us();
    in.state = core::gate_state_from_wire(link_->status().state);
    state_ = in.state;
    in.events = events_;
    in.self_test_ok = in.state == core::GateState::kOpen || in.state == core::GateState::kArmed ||
                      in.state == core::GateState::kClosing || in.state == core::GateState::kClosed;
    const auto h = link_->config_hash_ok();
    in.config_hash_ok = h.has_value() && *h;
    stack.on_gate(in);
    events_ = 0;
    news_ = false;
  }
  // Preflight configuration of the gate (what the onboard app does before a mission): the bench
  // gate has servo feedback and a latch switch fitted; tell the gate, then ask for its info pages
  // so that the link sees the gate's new configuration hash (which ARM quotes).
  // Parameters are writable only while the gate is OPEN (after its self-test).
  if (config_step_ >= 0 && config_step_ < 2 && link_->have_status() &&
      link_->status().state == gatecan::GateState::Open) {
    const auto& pr = link_->param_result();
    const auto idx = config_step_ == 0 ? gatecan::ParamIndex::ServoFeedbackFitted
                                       : gatecan::ParamIndex::LatchSwitchFitted;
    if (pr.state == gatelink::ParamResult::State::Done &&
        pr.index == static_cast<std::uint8_t>(idx)) {
      ++config_step_;
      if (config_step_ == 2) link_->command(gatecan::Command::RequestInfo, 0, t_us);
    } else if (pr.state != gatelink::ParamResult::State::Pending) {
      if (pr.state == gatelink::ParamResult::State::Failed && ++config_failures_ > 10) {
        config_step_ = -1;  // give up: the stack's preflight will see the gate as misconfigured
      } else {
        (void)link_->request_param_set(static_cast<std::uint8_t>(idx), 1, t_us);
      }
    }
  }
  // Onboard -> gate.
  gatecan::CanFrame out[16];
  const std::size_t n = link_->poll(t_us, out, 16);
  for (std::size_t i = 0; i < n; ++i) up_.send(out[i], t_us);
  while (auto rx = up_.receive(t_us)) {
    if (!hung_) host_->push_rx(rx->first);
  }
}

void GateLoop::command(micros_t t_us, core::GateCommand c, core::MissionPhase phase,
                       bool terminal_rise) {
  link_->set_phase(core::mission_phase_to_wire(phase), core::heartbeat_flags(terminal_rise));
  if (c == core::GateCommand::kNone) {
    last_cmd_ = c;
    return;
  }
  // The stack repeats its request every step while it waits: pass it on every 200 ms.
  if (c == last_cmd_ && t_us - last_cmd_us_ < 200'000) return;
  last_cmd_ = c;
  last_cmd_us_ = t_us;
  switch (c) {
    case core::GateCommand::kArm:
      link_->arm(t_us);
      break;
    case core::GateCommand::kDisarmGate:
      link_->command(gatecan::Command::Disarm, 0, t_us);
      break;
    default:
      break;  // kRelease is never sent in flight (the stack filters it too)
  }
}

double GateLoop::closed_fraction() const {
  return servo_closed_fraction(*host_);
}

std::uint32_t GateLoop::can_lost() const {
  return up_.counters().lost + down_.counters().lost;
}
std::uint32_t GateLoop::can_corrupted() const {
  return up_.counters().corrupted + down_.counters().corrupted;
}
std::uint32_t GateLoop::can_rejected() const {
  const auto& c = link_->rx_counters();
  return c.unknown_id + c.wrong_dlc + c.bad_version + c.bad_crc + c.bad_payload +
         c.repeated_counter + c.stale_counter;
}

}  // namespace airdock::bench
