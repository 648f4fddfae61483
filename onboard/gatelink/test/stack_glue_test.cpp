// SPDX-License-Identifier: MIT
// StackGlue against the gate firmware (its logic and node on the host HAL) over a link that
// loses 20 % of the frames each way: the preflight configuration completes (retries, read-back,
// the hash page asked for again), and the latch, the hanging load and the closed-empty state
// reach the stack as runs of consecutive status frames, never as one frame.
#include "gatelink/stack_glue.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "gate/gate_host.hpp"

namespace airdock::gatelink {
namespace {

namespace gc = airdock::gatecan;

// The gate and the glue with a lossy CAN between them (each frame lost with loss_prob, its own
// LCG per direction so the two directions are independent).
struct LossyBench {
  explicit LossyBench(double loss_prob, std::uint32_t seed)
      : loss(loss_prob), up_state(seed * 2654435761u + 1u), down_state(seed * 40503u + 7u) {
    gate::host::GateHostOptions o;
    o.hal.servo_feedback = true;
    o.hal.latch_switch = true;
    o.hal.loadcell.seed = seed;
    o.start_us = (std::int64_t{1} << 32) - 3'000'000;  // the gate clock crosses its wrap
    gate = std::make_unique<gate::host::GateHost>(o);
    gate_offset_us = o.start_us;
  }
  static bool lost(std::uint32_t& st, double p) {
    st = st * 1664525u + 1013904223u;
    return static_cast<double>(st >> 8) / static_cast<double>(1u << 24) < p;
  }
  // One 10 ms control step: the gate runs to t, frames both ways, the stack's request.
  void step(core::GateCommand cmd = core::GateCommand::kNone,
            core::MissionPhase phase = core::MissionPhase::kPreflight) {
    t += 10'000;
    gate->run_until(t + gate_offset_us);
    gc::CanFrame f;
    while (gate->pop_tx(f)) {
      if (f.id == static_cast<std::uint32_t>(gc::MsgId::GateStatus)) ++status_sent;
      if (lost(down_state, loss)) continue;
      glue.on_frame(f, t);
    }
    glue.step(t, stack);
    glue.command(t, cmd, phase);
    out.clear();
    glue.poll(t, out);
    for (const auto& g : out) {
      if (!lost(up_state, loss)) gate->push_rx(g);
    }
  }
  double loss;
  std::uint32_t up_state, down_state;
  std::unique_ptr<gate::host::GateHost> gate;
  micros_t gate_offset_us = 0;
  micros_t t = 0;
  StackGlue glue{GateHardware{true, true}};
  core::DockingStack stack{};
  std::vector<gc::CanFrame> out;
  int status_sent = 0;
};

// At 20 % loss each way the configuration completes on every seed: both parameters written and
// read back, and the gate's configuration hash seen and equal to the expected one.
TEST(StackGlue, ConfigurationCompletesAtTwentyPercentLoss) {
  int worst_ms = 0;
  for (std::uint32_t seed = 1; seed <= 30; ++seed) {
    LossyBench b(0.2, seed);
    int ms = 0;
    while (!(b.glue.configured() && b.glue.hash_ok()) && ms < 20'000) {
      b.step();
      ms += 10;
    }
    ASSERT_TRUE(b.glue.configured()) << "seed " << seed;
    ASSERT_FALSE(b.glue.config_failed());
    EXPECT_TRUE(b.glue.hash_ok()) << "seed " << seed;
    const auto& p = b.gate->node().params();
    EXPECT_EQ(p.get(gc::ParamIndex::ServoFeedbackFitted), 1);
    EXPECT_EQ(p.get(gc::ParamIndex::LatchSwitchFitted), 1);
    EXPECT_GT(b.glue.link().counters().param_resends + b.glue.link().rx_counters().lost_frames, 0u)
        << "the link lost nothing: the test proves nothing";
    worst_ms = std::max(worst_ms, ms);
  }
  std::printf("configuration at 20 %% loss: worst %d ms (simulated) over 30 seeds\n", worst_ms);
}

// Without loss the same sequence completes too (and the read-back did not make it slower than
// a handful of round trips).
TEST(StackGlue, ConfigurationWithoutLoss) {
  LossyBench b(0.0, 3);
  int ms = 0;
  while (!(b.glue.configured() && b.glue.hash_ok()) && ms < 5'000) {
    b.step();
    ms += 10;
  }
  EXPECT_TRUE(b.glue.configured());
  EXPECT_TRUE(b.glue.hash_ok());
  EXPECT_LT(ms, 2'000);
}

// Latch, hanging load, closed empty and the reopen at 20 % loss: each flag reaches the stack as
// a run of consecutive status frames; one status frame never makes a run of 3; the gate refuses
// the reopen while the bar hangs in it and opens once it is empty.
TEST(StackGlue, GateStatusFromRepeatedFramesAtTwentyPercentLoss) {
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    LossyBench b(0.2, seed);
    for (int k = 0; k < 2'000 && !(b.glue.configured() && b.glue.hash_ok()); ++k) b.step();
    ASSERT_TRUE(b.glue.hash_ok());
    // ARM (repeated by the mission every 500 ms until the gate reports ARMED).
    for (int k = 0; k < 300 && b.glue.state() != core::GateState::kArmed; ++k) {
      b.step(k % 50 == 0 ? core::GateCommand::kArm : core::GateCommand::kNone,
             core::MissionPhase::kArmGate);
    }
    ASSERT_EQ(b.glue.state(), core::GateState::kArmed) << "seed " << seed;
    for (int k = 0; k < 100; ++k) b.step(core::GateCommand::kNone, core::MissionPhase::kApproach);
    // The bar pushes the floor: contact, close; the latch switch closes with the servo.
    b.gate->set_force_n(6.0f);
    int steps = 0;
    while (b.glue.last_input().latch_frames < 3 && steps < 300) {
      b.step(core::GateCommand::kNone, core::MissionPhase::kCaptured);
      ++steps;
      // A run of 3 needs 3 status frames received after the close: never the first one.
      if (b.glue.last_input().state == core::GateState::kClosed &&
          b.glue.last_input().latch_frames == 1) {
        EXPECT_LT(b.glue.last_input().latch_frames, 3);
      }
    }
    ASSERT_GE(b.glue.last_input().latch_frames, 3) << "seed " << seed;
    EXPECT_LT(steps, 60) << "latch within 0.6 s at 20 % loss";
    EXPECT_EQ(b.glue.last_input().hanging_frames, 0);
    EXPECT_EQ(b.glue.last_input().hanging_load, core::HangingLoad::kNo);
    // The follower pulls: the bar hangs in the gate.
    b.gate->set_force_n(-2.4f);
    for (int k = 0; k < 100 && b.glue.last_input().hanging_frames < 3; ++k) {
      b.step(core::GateCommand::kNone, core::MissionPhase::kCaptured);
    }
    ASSERT_GE(b.glue.last_input().hanging_frames, 3) << "seed " << seed;
    EXPECT_EQ(b.glue.last_input().hanging_load, core::HangingLoad::kYes);
    EXPECT_EQ(b.glue.last_input().empty_frames, 0);
    // A reopen now (the mission never sends it with a hanging load): refused by the gate.
    for (int k = 0; k < 100; ++k) {
      b.step(k % 25 == 0 ? core::GateCommand::kReopenEmpty : core::GateCommand::kNone,
             core::MissionPhase::kMissed);
    }
    EXPECT_EQ(b.gate->node().state().state, gate::State::kClosed) << "seed " << seed;
    // Nothing on the gauge: closed empty after 0.3 s; the reopen opens it.
    b.gate->set_force_n(0.0f);
    for (int k = 0; k < 100 && b.glue.last_input().empty_frames < 3; ++k) {
      b.step(core::GateCommand::kNone, core::MissionPhase::kMissed);
    }
    ASSERT_GE(b.glue.last_input().empty_frames, 3) << "seed " << seed;
    EXPECT_EQ(b.glue.last_input().hanging_frames, 0);
    for (int k = 0; k < 300 && b.glue.state() != core::GateState::kOpen; ++k) {
      b.step(k % 50 == 0 ? core::GateCommand::kReopenEmpty : core::GateCommand::kNone,
             core::MissionPhase::kGoAround);
    }
    EXPECT_EQ(b.glue.state(), core::GateState::kOpen) << "seed " << seed;
    EXPECT_EQ(b.glue.last_input().latch_frames, 0);
  }
}

}  // namespace
}  // namespace airdock::gatelink
