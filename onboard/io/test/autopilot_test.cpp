// SPDX-License-Identifier: MIT
// Autopilot protocol logic as timelines: PX4 offboard engagement only after the setpoint stream,
// ArduPilot GUIDED_NOGPS, pilot takeover on the first heartbeat showing it, link loss, command
// retries / rejection, forced disarm, TIMESYNC offset estimation.
#include <gtest/gtest.h>

#include <cmath>

#include "airdock/io/autopilot.hpp"

using namespace airdock::io::autopilot;
using airdock::micros_t;
using airdock::io::mavlink::CommandAck;
using airdock::io::mavlink::Heartbeat;
using airdock::io::mavlink::Timesync;

namespace {
Heartbeat px4_hb(std::uint32_t main_mode, bool armed) {
  Heartbeat hb;
  hb.type = 2;
  hb.autopilot = kMavAutopilotPx4;
  hb.base_mode =
      static_cast<std::uint8_t>(kModeFlagCustomModeEnabled | (armed ? kModeFlagSafetyArmed : 0));
  hb.custom_mode = main_mode << 16;
  return hb;
}
Heartbeat apm_hb(std::uint32_t mode) {
  Heartbeat hb;
  hb.type = 2;
  hb.autopilot = kMavAutopilotArduPilot;
  hb.base_mode = kModeFlagCustomModeEnabled | kModeFlagSafetyArmed;
  hb.custom_mode = mode;
  return hb;
}
constexpr std::uint32_t kPx4Position = 3;
}  // namespace

TEST(AutopilotCommands, ModeArmAndForcedDisarm) {
  const auto px4 = set_mode_command(ModeSpec::px4_offboard(), {1, 1});
  EXPECT_EQ(px4.command, 176);
  EXPECT_EQ(px4.param[0], 1.0F);
  EXPECT_EQ(px4.param[1], 6.0F);
  EXPECT_EQ(px4.param[2], 0.0F);
  const auto apm = set_mode_command(ModeSpec::ardupilot_guided_nogps(), {1, 1});
  EXPECT_EQ(apm.param[1], 20.0F);
  const auto arm = arm_command({1, 1}, true, false);
  EXPECT_EQ(arm.command, 400);
  EXPECT_EQ(arm.param[0], 1.0F);
  EXPECT_EQ(arm.param[1], 0.0F);
  const auto kill = arm_command({1, 1}, false, true);
  EXPECT_EQ(kill.param[0], 0.0F);
  EXPECT_EQ(kill.param[1], 21196.0F);
  const auto hold = hold_mode_command(Flavour::Px4, {1, 1});
  EXPECT_EQ(hold.param[1], 4.0F);
  EXPECT_EQ(hold.param[2], 3.0F);
  EXPECT_EQ(hold_mode_command(Flavour::ArduPilot, {1, 1}).param[1], 5.0F);
  const auto hb = companion_heartbeat();
  EXPECT_EQ(hb.type, 18);
  EXPECT_EQ(hb.autopilot, 8);
}

TEST(AutopilotCommands, ModeRecognition) {
  EXPECT_TRUE(ModeSpec::px4_offboard().engaged_in(px4_hb(6, true)));
  EXPECT_FALSE(ModeSpec::px4_offboard().engaged_in(px4_hb(kPx4Position, true)));
  auto no_custom = px4_hb(6, true);
  no_custom.base_mode = kModeFlagSafetyArmed;
  EXPECT_FALSE(ModeSpec::px4_offboard().engaged_in(no_custom));
  EXPECT_TRUE(ModeSpec::ardupilot_guided_nogps().engaged_in(apm_hb(20)));
  EXPECT_FALSE(ModeSpec::ardupilot_guided_nogps().engaged_in(apm_hb(4)));
  EXPECT_TRUE(is_armed(px4_hb(6, true)));
  EXPECT_FALSE(is_armed(px4_hb(6, false)));
}

TEST(AutopilotSetpoint, NormalisesClampsAndRejectsBadInput) {
  auto s = attitude_setpoint({2, 0, 0, 0}, 1.7, 99, {1, 1});
  ASSERT_TRUE(s);
  EXPECT_EQ(s->q[0], 1.0F);
  EXPECT_EQ(s->thrust, 1.0F);
  EXPECT_EQ(s->type_mask, 7);
  EXPECT_EQ(s->time_boot_ms, 99U);
  EXPECT_EQ(attitude_setpoint({1, 0, 0, 0}, -0.5, 0, {})->thrust, 0.0F);
  EXPECT_EQ(attitude_setpoint({0, 0, 0, 0}, 0.5, 0, {}).error(), SetpointError::ZeroQuaternion);
  EXPECT_EQ(attitude_setpoint({NAN, 0, 0, 1}, 0.5, 0, {}).error(), SetpointError::NonFinite);
  EXPECT_EQ(attitude_setpoint({1, 0, 0, 0}, INFINITY, 0, {}).error(), SetpointError::NonFinite);
}

TEST(AutopilotSequencer, Px4OffboardOnlyAfterTheSetpointStreamThenTakeover) {
  Sequencer seq;  // PX4 offboard, 1 s of stream, 10 setpoints
  micros_t t = 0;
  seq.request_engage(t);
  EXPECT_EQ(seq.state(), Sequencer::State::WaitHeartbeat);
  seq.on_heartbeat(px4_hb(kPx4Position, true), t);
  EXPECT_EQ(seq.state(), Sequencer::State::Streaming);
  int mode_requests = 0;
  micros_t first_request = -1;
  for (; t <= 3'000'000; t += 20'000) {  // 50 Hz control loop
    if (t % 500'000 == 0) seq.on_heartbeat(px4_hb(kPx4Position, true), t);
    seq.note_setpoint_sent(t);
    auto out = seq.tick(t);
    if (out.command && out.command->command == kCmdDoSetMode) {
      if (first_request < 0) first_request = t;
      ++mode_requests;
      seq.on_command_ack(CommandAck{176, kMavResultAccepted, 0, 0, 0, 0}, t);
      break;
    }
  }
  // The request came only after a full second of streaming at 50 Hz.
  EXPECT_EQ(first_request, 1'000'000);
  EXPECT_EQ(mode_requests, 1);
  EXPECT_EQ(seq.state(), Sequencer::State::Requested);
  auto ev = seq.on_heartbeat(px4_hb(6, true), t + 100'000);
  EXPECT_TRUE(ev.engaged);
  EXPECT_EQ(seq.state(), Sequencer::State::Engaged);
  // The pilot flips the switch: the first heartbeat in POSCTL reports the takeover.
  ev = seq.on_heartbeat(px4_hb(kPx4Position, true), t + 200'000);
  EXPECT_TRUE(ev.pilot_takeover);
  EXPECT_EQ(seq.state(), Sequencer::State::TakenOver);
}

TEST(AutopilotSequencer, ArduPilotGuidedNoGpsEngages) {
  Sequencer::Config c;
  c.mode = ModeSpec::ardupilot_guided_nogps();
  c.min_stream_us = 200'000;
  c.min_setpoints = 5;
  Sequencer seq(c);
  seq.on_heartbeat(apm_hb(5), 0);  // LOITER
  seq.request_engage(0);
  std::optional<airdock::io::mavlink::CommandLong> sent;
  for (micros_t t = 0; t < 1'000'000 && !sent; t += 40'000) {
    seq.note_setpoint_sent(t);
    sent = seq.tick(t).command;
  }
  ASSERT_TRUE(sent);
  EXPECT_EQ(sent->param[1], 20.0F);
  EXPECT_TRUE(seq.on_heartbeat(apm_hb(20), 300'000).engaged);
}

TEST(AutopilotSequencer, RejectionRetriesAndLinkLoss) {
  Sequencer::Config c;
  c.min_stream_us = 0;
  c.min_setpoints = 1;
  Sequencer seq(c);
  seq.on_heartbeat(px4_hb(kPx4Position, false), 0);
  seq.request_engage(0);
  seq.note_setpoint_sent(0);
  auto out = seq.tick(0);
  ASSERT_TRUE(out.command);
  EXPECT_EQ(out.command->confirmation, 0);
  auto ev = seq.on_command_ack(CommandAck{176, 4 /*FAILED*/, 0, 0, 0, 0}, 10);
  EXPECT_TRUE(ev.command_failed);
  EXPECT_EQ(ev.failed_result, 4);
  EXPECT_EQ(seq.state(), Sequencer::State::Failed);

  // Arming with no ACK: resent every 0.5 s with rising confirmation, then reported as failed.
  seq.request_arm(0);
  int sends = 0;
  bool failed = false;
  for (micros_t t = 0; t < 4'000'000; t += 100'000) {
    if (t % 1'000'000 == 0) seq.on_heartbeat(px4_hb(kPx4Position, false), t);
    seq.note_setpoint_sent(t);
    auto o = seq.tick(t);
    if (o.command) {
      EXPECT_EQ(o.command->confirmation, sends);
      ++sends;
    }
    if (o.events.command_failed) {
      failed = true;
      EXPECT_EQ(o.events.failed_command, 400);
      EXPECT_EQ(o.events.failed_result, 255);
    }
  }
  EXPECT_EQ(sends, 6);
  EXPECT_TRUE(failed);

  // Heartbeats stop: link lost after the timeout, once.
  const micros_t last_hb = 3'000'000;
  int lost = 0;
  for (micros_t t = 4'000'000; t < 6'000'000; t += 100'000) lost += seq.tick(t).events.link_lost;
  EXPECT_EQ(lost, 1);
  EXPECT_EQ(seq.state(), Sequencer::State::LinkLost);
  EXPECT_FALSE(seq.link_up());
  (void)last_hb;
}

namespace {
// A sequencer engaged in OFFBOARD at 10 ms (no minimum stream).
Sequencer engaged_sequencer() {
  Sequencer::Config c;
  c.min_stream_us = 0;
  c.min_setpoints = 1;
  Sequencer seq(c);
  seq.on_heartbeat(px4_hb(kPx4Position, true), 0);
  seq.request_engage(0);
  seq.note_setpoint_sent(0);
  EXPECT_TRUE(seq.tick(0).command);
  seq.on_heartbeat(px4_hb(6, true), 10'000);
  return seq;
}
}  // namespace

TEST(AutopilotSequencer, NoReengagementWhenTheLinkReturns) {
  Sequencer seq = engaged_sequencer();
  ASSERT_EQ(seq.state(), Sequencer::State::Engaged);
  ASSERT_TRUE(seq.tick(2'000'000).events.link_lost);  // no heartbeat for 1.99 s
  // The link returns (the autopilot in its offboard-loss hold): ready, not streaming, and no
  // mode request however long setpoints were offered.
  seq.on_heartbeat(px4_hb(kPx4Position, true), 3'000'000);
  EXPECT_EQ(seq.state(), Sequencer::State::Ready);
  for (micros_t t = 3'000'000; t < 5'000'000; t += 10'000) {
    if (t % 500'000 == 0) seq.on_heartbeat(px4_hb(kPx4Position, true), t);
    seq.note_setpoint_sent(t);
    EXPECT_FALSE(seq.tick(t).command) << t;
  }
  // The operator starts again: engages as before.
  seq.request_engage(5'000'000);
  seq.note_setpoint_sent(5'000'000);
  EXPECT_TRUE(seq.tick(5'000'000).command);
}

TEST(AutopilotSequencer, SetpointGapWhileEngagedIsReported) {
  Sequencer seq = engaged_sequencer();
  ASSERT_EQ(seq.state(), Sequencer::State::Engaged);
  EXPECT_FALSE(seq.tick(200'000).events.setpoint_gap);
  EXPECT_TRUE(seq.tick(400'000).events.setpoint_gap);
  EXPECT_FALSE(seq.tick(420'000).events.setpoint_gap);  // reported once
}

TEST(AutopilotTimeSync, AnswersRequestsAndEstimatesOffset) {
  TimeSync ts;
  // The autopilot asks: we answer with our time and its ts1.
  auto reply = ts.on_message(Timesync{0, 555, 0, 0}, 1000, {1, 1});
  ASSERT_TRUE(reply);
  EXPECT_EQ(reply->tc1, 1'000'000);
  EXPECT_EQ(reply->ts1, 555);
  EXPECT_EQ(reply->target_system, 1);

  // Remote clock = local + 5 s; one-way delays 1 ms and 3 ms alternately (asymmetry -> +-1 ms).
  const std::int64_t offset_us = 5'000'000;
  micros_t t = 10'000'000;
  for (int i = 0; i < 40; ++i) {
    const auto req = ts.make_request(t);
    const micros_t up = (i % 2) ? 1000 : 3000;
    const micros_t down = 4000 - up;
    const std::int64_t tc1 = (t + up + offset_us) * 1000;
    EXPECT_FALSE(ts.on_message(Timesync{tc1, req.ts1, 0, 0}, t + up + down, {1, 1}));
    t += 100'000;
  }
  ASSERT_TRUE(ts.valid());
  EXPECT_NEAR(static_cast<double>(ts.offset_us()), 5'000'000.0, 1100.0);
  EXPECT_EQ(ts.last_rtt_us(), 4000);

  // A reply that is not to one of our requests is ignored; a 50 ms round trip is rejected.
  const auto before = ts.offset_us();
  EXPECT_FALSE(ts.on_message(Timesync{123, 987654321, 0, 0}, t, {1, 1}));
  const auto req = ts.make_request(t);
  ts.on_message(Timesync{(t + offset_us + 40'000) * 1000, req.ts1, 0, 0}, t + 50'000, {1, 1});
  EXPECT_EQ(ts.rejected(), 1U);
  EXPECT_EQ(ts.offset_us(), before);
}
