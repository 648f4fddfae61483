// SPDX-License-Identifier: MIT
#include "node_scenario.hpp"

#include "gate/node.hpp"

namespace airdock::gate::qemu {
namespace {

namespace gc = airdock::gatecan;

class RamHal final : public hal::Hal {
 public:
  std::uint32_t now_us32() override { return now; }
  bool loadcell_read(std::int32_t& counts) override {
    if (now < next_sample) return false;
    next_sample = now + 12'500;
    noise = noise * 1103515245u + 12345u;
    counts = 12'000 + static_cast<std::int32_t>(force_n * 1.0e5f) +
             static_cast<std::int32_t>((noise >> 16) % 200u);
    return true;
  }
  void servo_set_pulse_us(std::uint16_t us) override { pulse = us; }
  bool servo_feedback_deg(float&) override { return false; }
  bool latch_switch(bool&) override { return false; }
  bool can_send(const gc::CanFrame& f) override {
    last_tx = f;
    ++sent;
    return true;
  }
  bool can_receive(gc::CanFrame& f) override {
    if (rx_head == rx_tail) return false;
    f = rx[rx_head++ % 16];
    return true;
  }
  hal::CanStatus can_status() override { return {}; }
  void watchdog_kick() override {}
  bool backup_latched_closed() override { return latched; }
  void backup_set_latched_closed(bool c) override { latched = c; }
  bool params_load(gc::ParamValues&) override { return false; }
  bool params_store(const gc::ParamValues&) override { return true; }
  bool driver_fault() override { return false; }
  void push(const gc::CanFrame& f) { rx[rx_tail++ % 16] = f; }

  std::uint32_t now = 0xFFFF0000u;  // crosses the u32 wrap after 65 ms
  std::uint32_t next_sample = 0;
  std::uint32_t noise = 1;
  float force_n = 0.0f;
  std::uint16_t pulse = 0;
  bool latched = false;
  gc::CanFrame rx[16]{};
  std::uint32_t rx_head = 0, rx_tail = 0;
  gc::CanFrame last_tx{};
  std::uint32_t sent = 0;
};

RamHal g_hal;

}  // namespace

NodeScenarioResult run_node_scenario(void (*before)(), void (*after)()) {
  NodeScenarioResult r;
  static GateNode node(g_hal, NodeOptions{});
  gc::Sender tx;
  const auto iterate = [&](int n) {
    for (int i = 0; i < n; ++i) {
      if ((r.iterations % 100) == 0) {
        g_hal.push(tx.make(gc::OnboardHeartbeat{gc::MissionPhase::Approach, 0, r.iterations}));
      }
      if (before != nullptr) before();
      node.iterate();
      if (after != nullptr) after();
      g_hal.now += 1000;
      ++r.iterations;
    }
  };
  iterate(400);
  if (node.state().state != State::kOpen) {
    r.failure = "not OPEN after self-test";
    return r;
  }
  const auto thr = static_cast<std::uint8_t>(gc::ParamIndex::ContactThreshold_mN);
  g_hal.push(tx.make(gc::ParamSet{thr, 1, 2500}, g_hal.now));
  iterate(2);
  g_hal.push(tx.make(gc::GateCommand{gc::Command::Arm, 0, node.config().config_hash}, g_hal.now));
  iterate(100);
  if (node.state().state != State::kArmed) {
    r.failure = "ARM refused";
    return r;
  }
  // The worst receive case: 8 frames waiting (commands, params, gets, a bad one) at once.
  for (int k = 0; k < 2; ++k) {
    g_hal.push(tx.make(gc::ParamGet{thr, 2}));
    g_hal.push(tx.make(gc::ParamSet{thr, 3, 2600}, g_hal.now));  // refused: armed
    g_hal.push(tx.make(gc::GateCommand{gc::Command::Tare, 1, 0}, g_hal.now));
    gc::CanFrame bad = tx.make(gc::GateCommand{gc::Command::ManualClose, 2, 0}, g_hal.now);
    bad.data[0] ^= 1u;  // bad CRC
    g_hal.push(bad);
  }
  iterate(50);
  g_hal.force_n = 8.0f;
  iterate(200);
  if (node.state().state != State::kClosed || g_hal.pulse != node.config().servo_closed_us) {
    r.failure = "contact did not close the gate";
    return r;
  }
  if (node.rx_counters().bad_crc != 2) {
    r.failure = "bad-CRC frames not counted";
    return r;
  }
  r.passed = true;
  return r;
}

}  // namespace airdock::gate::qemu
