// SPDX-License-Identifier: MIT
// GateGlue against the gate firmware's own logic on its host HAL (airdock_gate_host): the
// self-test passes, the configured hardware is written, the configuration hash then matches, and
// the stack's ARM request reaches the gate; the CAN record encoding round-trips.
#include "airdock/app/gate_glue.hpp"

#include <gtest/gtest.h>

#include "gate/gate_host.hpp"

using namespace airdock;

namespace {

struct Rig {
  gate::host::GateHost host;
  app::GateGlue glue{app::GateHardware{true, true}};
  core::DockingStack stack{core::DockingStackConfig{}};
  micros_t offset_us = (std::int64_t{1} << 32) - 3'000'000;  // gate clock near its wrap

  static gate::host::GateHostOptions opts() {
    gate::host::GateHostOptions o;
    o.bench_build = false;
    o.hal.servo_feedback = true;
    o.hal.latch_switch = true;
    o.hal.loadcell.vibration_n = 0.0f;
    o.hal.loadcell.noise_n = 0.0f;
    o.start_us = (std::int64_t{1} << 32) - 3'000'000;
    return o;
  }
  Rig() : host(opts()) {}

  core::StackOutput run(micros_t from_us, micros_t to_us) {
    core::StackOutput out{};
    for (micros_t t = from_us; t < to_us; t += 1000) {
      host.run_until(t + offset_us);
      gatecan::CanFrame f;
      while (host.pop_tx(f)) glue.on_frame(f, t);
      if (t % 20'000 == 0) {
        glue.step(t, stack);
        out = stack.step(t);
        glue.command(t, out.gate_command, out.phase);
        std::vector<gatecan::CanFrame> tx;
        glue.poll(t, tx);
        for (const auto& g : tx) host.push_rx(g);
      }
    }
    return out;
  }
};

}  // namespace

TEST(GateGlue, SelfTestConfigurationAndHashAgainstTheGateFirmware) {
  Rig rig;
  ASSERT_TRUE(rig.stack.ok());
  EXPECT_FALSE(rig.glue.self_test_ok());
  rig.run(0, 4'000'000);
  EXPECT_EQ(rig.glue.state(), core::GateState::kOpen);
  EXPECT_TRUE(rig.glue.self_test_ok());
  EXPECT_TRUE(rig.glue.configured());
  EXPECT_FALSE(rig.glue.config_failed());
  EXPECT_TRUE(rig.glue.hash_ok());
  EXPECT_FALSE(rig.glue.link().gate_silent());
}

TEST(GateGlue, ArmCommandReachesTheGate) {
  Rig rig;
  rig.run(0, 4'000'000);
  ASSERT_TRUE(rig.glue.hash_ok());
  // What the stack asks in ARM_GATE: the glue passes it on and the gate arms.
  for (micros_t t = 4'000'000; t < 5'000'000; t += 20'000) {
    rig.host.run_until(t + rig.offset_us);
    gatecan::CanFrame f;
    while (rig.host.pop_tx(f)) rig.glue.on_frame(f, t);
    rig.glue.step(t, rig.stack);
    rig.glue.command(t, core::GateCommand::kArm, core::MissionPhase::kArmGate);
    std::vector<gatecan::CanFrame> tx;
    rig.glue.poll(t, tx);
    for (const auto& g : tx) rig.host.push_rx(g);
  }
  EXPECT_EQ(rig.glue.state(), core::GateState::kArmed);
}

TEST(GateGlue, CanRecordRoundTripAndMalformedTail) {
  std::vector<gatecan::CanFrame> in(3);
  for (std::size_t i = 0; i < in.size(); ++i) {
    in[i].id = 0x200 + static_cast<std::uint32_t>(i);
    in[i].dlc = static_cast<std::uint8_t>(8 - i);
    for (int k = 0; k < 8; ++k) in[i].data[k] = static_cast<std::uint8_t>(i * 16 + k);
  }
  std::vector<std::uint8_t> bytes;
  app::encode_can_frames(in, bytes);
  ASSERT_EQ(bytes.size(), 3 * app::kCanRecordLen);
  std::vector<gatecan::CanFrame> out;
  EXPECT_EQ(app::decode_can_frames(bytes, out), 0u);
  ASSERT_EQ(out.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(out[i] == in[i]);
  bytes[4] = 9;        // DLC 9 in the first frame
  bytes.push_back(1);  // and a partial frame at the end
  out.clear();
  EXPECT_EQ(app::decode_can_frames(bytes, out), 2u);
  EXPECT_EQ(out.size(), 2u);
}
