// SPDX-License-Identifier: MIT
// GateLink (pure) against hand-made gate frames on simulated time: heartbeat rate, rejection of
// every bad-frame class, parameter retries and acks, silence, clock offset across the u32 wrap,
// configuration hash, command answers, gate reboot.
#include "gatelink/link.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace airdock::gatelink {
namespace {
namespace gc = airdock::gatecan;

RxItem rx(const gc::CanFrame& f, micros_t t) {
  RxItem r;
  r.frame = f;
  r.rx_time_us = t;
  return r;
}

std::vector<gc::CanFrame> poll_all(GateLink& l, micros_t now) {
  gc::CanFrame out[16];
  const std::size_t n = l.poll(now, out, 16);
  return {out, out + n};
}

// The gate clock reported in a GateTime frame received at local time t.
void hear_gate_time(GateLink& l, gc::Sender& gate, std::uint32_t gate_us, micros_t t) {
  gc::GateTime m;
  m.gate_time_us = gate_us;
  l.on_rx(rx(gate.make(m), t));
}

// The onboard side's request frames, as the gate (clock gate_us) decodes them.
template <typename M>
Expected<M, gc::DecodeError> gate_decode(const gc::CanFrame& f, std::uint32_t gate_us) {
  return gc::decode<M>(f, gc::Freshness::at(gate_us));
}

gc::GateStatus status(gc::GateState s) {
  gc::GateStatus m;
  m.state = s;
  m.force_cN = 123;
  return m;
}

TEST(GateLink, HeartbeatAt10HzWithPhaseAndFreshCounters) {
  GateLink l;
  l.set_phase(gc::MissionPhase::Approach, 1);
  int beats = 0;
  int last_counter = -1;
  for (micros_t t = 0; t < 1'000'000; t += 1'000) {
    for (const auto& f : poll_all(l, t)) {
      auto hb = gc::decode<gc::OnboardHeartbeat>(f);
      ASSERT_TRUE(hb.has_value());
      EXPECT_EQ(hb->phase, gc::MissionPhase::Approach);
      EXPECT_EQ(hb->onboard_time_ms, static_cast<std::uint32_t>(t / 1000));
      const int c = gc::frame_counter(f);
      if (last_counter >= 0) {
        EXPECT_EQ(c, (last_counter + 1) % 16);
      }
      last_counter = c;
      ++beats;
    }
  }
  EXPECT_EQ(beats, 10);
}

// A change of the heartbeat flags (the terminal rise starts or ends: the gate's contact path
// depends on it) goes out at the next poll, not on the 10 Hz grid; the grid restarts from there.
TEST(GateLink, HeartbeatSentAtOnceWhenTheFlagsChange) {
  GateLink l;
  l.set_phase(gc::MissionPhase::Approach, 0);
  std::vector<std::pair<micros_t, std::uint8_t>> beats;
  for (micros_t t = 0; t < 1'000'000; t += 1'000) {
    if (t == 234'000) l.set_phase(gc::MissionPhase::Approach, 4);
    if (t == 250'000) l.set_phase(gc::MissionPhase::Approach, 4);  // unchanged: no extra beat
    if (t == 567'000) l.set_phase(gc::MissionPhase::Approach, 0);
    for (const auto& f : poll_all(l, t)) {
      auto hb = gc::decode<gc::OnboardHeartbeat>(f);
      ASSERT_TRUE(hb.has_value());
      beats.emplace_back(t, hb->flags);
    }
  }
  ASSERT_EQ(beats.size(), 12u);
  EXPECT_EQ(beats[0], (std::pair<micros_t, std::uint8_t>{0, 0}));
  EXPECT_EQ(beats[2], (std::pair<micros_t, std::uint8_t>{200'000, 0}));
  EXPECT_EQ(beats[3], (std::pair<micros_t, std::uint8_t>{234'000, 4}));
  EXPECT_EQ(beats[4], (std::pair<micros_t, std::uint8_t>{334'000, 4}));
  EXPECT_EQ(beats[6], (std::pair<micros_t, std::uint8_t>{534'000, 4}));
  EXPECT_EQ(beats[7], (std::pair<micros_t, std::uint8_t>{567'000, 0}));
  EXPECT_EQ(beats[11], (std::pair<micros_t, std::uint8_t>{967'000, 0}));
  // The deadline tells the caller's loop to poll at once after a change.
  l.set_phase(gc::MissionPhase::Approach, 4);
  EXPECT_EQ(l.next_deadline_us(), 0);
}

TEST(GateLink, ListenOnlySendsNoHeartbeat) {
  LinkConfig cfg;
  cfg.send_heartbeat = false;
  GateLink l(cfg);
  for (micros_t t = 0; t < 1'000'000; t += 10'000) EXPECT_TRUE(poll_all(l, t).empty());
}

TEST(GateLink, EveryBadFrameClassIsRejectedAndCounted) {
  GateLink l;
  gc::Sender s;
  micros_t t = 1000;
  const gc::CanFrame good = s.make(status(gc::GateState::Open));
  l.on_rx(rx(good, t += 1000));
  ASSERT_TRUE(l.have_status());
  EXPECT_EQ(l.rx_counters().accepted, 1u);

  gc::CanFrame bad_crc = s.make(status(gc::GateState::Armed));
  bad_crc.data[0] ^= 0x5A;
  l.on_rx(rx(bad_crc, t += 1000));
  gc::CanFrame wrong_dlc = s.make(status(gc::GateState::Armed));
  wrong_dlc.dlc = 5;
  l.on_rx(rx(wrong_dlc, t += 1000));
  gc::CanFrame unknown = good;
  unknown.id = 0x1F3;
  l.on_rx(rx(unknown, t += 1000));
  l.on_rx(rx(good, t += 1000));  // replayed: same alive counter as the last accepted
  gc::CanFrame bad_version = s.make(status(gc::GateState::Armed));
  bad_version.data[1] = static_cast<std::uint8_t>((bad_version.data[1] & 0x0F) | 0x70);
  gc::protect(bad_version, gc::find_message(0x100)->data_id, gc::frame_counter(bad_version));
  bad_version.data[1] = static_cast<std::uint8_t>((bad_version.data[1] & 0x0F) | 0x70);
  l.on_rx(rx(bad_version, t += 1000));

  const auto& c = l.rx_counters();
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(c.bad_crc, 1u);
  EXPECT_EQ(c.wrong_dlc, 1u);
  EXPECT_EQ(c.unknown_id, 1u);
  EXPECT_EQ(c.repeated_counter, 1u);
  EXPECT_EQ(c.bad_version, 1u);
  EXPECT_EQ(l.status().state, gc::GateState::Open);  // nothing rejected changed the view
}

TEST(GateLink, OwnDirectionFramesAreSkippedNotCountedAsBad) {
  GateLink l;
  gc::Sender s;
  gc::OnboardHeartbeat hb;
  l.on_rx(rx(s.make(hb), 10));
  EXPECT_EQ(l.counters().other_direction, 1u);
  EXPECT_EQ(l.rx_counters().unknown_id, 0u);
}

TEST(GateLink, ParamGetRetriesThenTimesOut) {
  LinkConfig cfg;
  cfg.param_retry_us = 100'000;
  cfg.param_retries = 3;
  cfg.send_heartbeat = false;
  GateLink l(cfg);
  ASSERT_TRUE(l.request_param_get(static_cast<std::uint8_t>(gc::ParamIndex::DebounceSamples), 0)
                  .has_value());
  EXPECT_EQ(l.request_param_get(0, 0).error(), LinkError::Busy);
  int sends = 0;
  for (micros_t t = 0; t <= 1'000'000; t += 10'000) {
    for (const auto& f : poll_all(l, t)) {
      auto g = gc::decode<gc::ParamGet>(f);
      ASSERT_TRUE(g.has_value());
      EXPECT_EQ(g->index, 1);
      ++sends;
    }
  }
  EXPECT_EQ(sends, 4);  // first send + 3 retries
  EXPECT_EQ(l.param_result().state, ParamResult::State::Failed);
  EXPECT_EQ(l.param_result().error, LinkError::Timeout);
  EXPECT_EQ(l.counters().param_resends, 3u);
  EXPECT_EQ(l.counters().param_timeouts, 1u);
}

TEST(GateLink, ParamSetAckMatchesIndexAndSequence) {
  LinkConfig cfg;
  cfg.send_heartbeat = false;
  GateLink l(cfg);
  gc::Sender gate;
  const auto idx = static_cast<std::uint8_t>(gc::ParamIndex::ContactThreshold_mN);
  EXPECT_EQ(l.request_param_set(idx, 1, 0).error(), LinkError::OutOfRange);
  EXPECT_EQ(l.request_param_set(200, 1, 0).error(), LinkError::UnknownParam);
  ASSERT_TRUE(l.request_param_set(idx, 4500, 0).has_value());
  EXPECT_TRUE(poll_all(l, 0).empty());  // a request waits for the gate clock
  hear_gate_time(l, gate, 7'000'000, 0);
  auto frames = poll_all(l, 0);
  ASSERT_EQ(frames.size(), 1u);
  auto req = gate_decode<gc::ParamSet>(frames[0], 7'000'000);
  ASSERT_TRUE(req.has_value());
  EXPECT_EQ(req->value, 4500);
  EXPECT_EQ(req->freshness, gc::freshness_at(7'000'000));

  gc::ParamAck stale;
  stale.index = idx;
  stale.sequence = static_cast<std::uint8_t>((req->freshness + 1) & 0x0F);
  stale.value = 1;
  l.on_rx(rx(gate.make(stale), 1000));
  EXPECT_EQ(l.param_result().state, ParamResult::State::Pending);  // not our answer

  gc::ParamAck ack;
  ack.index = idx;
  ack.sequence = static_cast<std::uint8_t>(req->freshness & 0x0F);
  ack.value = 4500;
  l.on_rx(rx(gate.make(ack), 2000));
  EXPECT_EQ(l.param_result().state, ParamResult::State::Done);
  EXPECT_EQ(l.param_result().value, 4500);
  // The expected configuration follows what the gate confirmed, so ARM quotes the new hash.
  gc::ParamValues p = gc::default_params();
  p.set(gc::ParamIndex::ContactThreshold_mN, 4500);
  EXPECT_EQ(l.expected_hash(), gc::config_hash(p));

  ASSERT_TRUE(l.request_param_set(idx, 5000, 3000).has_value());
  frames = poll_all(l, 3000);
  req = gate_decode<gc::ParamSet>(frames.at(0), 7'003'000);
  ASSERT_TRUE(req.has_value());
  ack.sequence = static_cast<std::uint8_t>(req->freshness & 0x0F);
  ack.status = gc::ParamStatus::NotWhileArmed;
  l.on_rx(rx(gate.make(ack), 4000));
  EXPECT_EQ(l.param_result().state, ParamResult::State::Failed);
  EXPECT_EQ(l.param_result().error, LinkError::Rejected);
  EXPECT_EQ(l.param_result().status, gc::ParamStatus::NotWhileArmed);
}

TEST(GateLink, SilenceDetectedWithinTimeoutAndEnds) {
  LinkConfig cfg;
  cfg.silence_timeout_us = 500'000;
  GateLink l(cfg);
  gc::Sender gate;
  micros_t t = 0;
  for (; t < 1'000'000; t += 20'000) {
    l.on_rx(rx(gate.make(status(gc::GateState::Open)), t));
    poll_all(l, t);
  }
  EXPECT_FALSE(l.gate_silent());
  const micros_t last = t - 20'000;
  micros_t detected = -1;
  for (; t < 2'000'000; t += 1'000) {
    poll_all(l, t);
    if (l.gate_silent()) {
      detected = t;
      break;
    }
  }
  ASSERT_GE(detected, 0);
  EXPECT_LE(detected - last, cfg.silence_timeout_us + 1'000);
  EXPECT_GE(detected - last, cfg.silence_timeout_us);
  LinkEvent e;
  bool saw_start = false;
  while (l.pop_event(e)) saw_start |= e.kind == LinkEvent::Kind::SilenceStarted;
  EXPECT_TRUE(saw_start);
  l.on_rx(rx(gate.make(status(gc::GateState::Open)), t + 5000));
  EXPECT_FALSE(l.gate_silent());
  ASSERT_TRUE(l.pop_event(e));
  EXPECT_EQ(e.kind, LinkEvent::Kind::SilenceEnded);
  EXPECT_EQ(l.counters().silences, 1u);
}

TEST(GateLink, ContactTimePlacedOnLocalClockAcrossGateClockWrap) {
  GateLink l;
  gc::Sender gate;
  // The gate's clock is 2^32 - 0.3 s at local time 10 s: it wraps during the run.
  const std::int64_t offset = -10'000'000 + 4'294'967'296LL - 300'000;
  auto gate_time = [&](micros_t local) { return static_cast<std::uint32_t>(local + offset); };
  std::uint32_t seed = 12345;
  for (micros_t t = 10'000'000; t < 11'000'000; t += 20'000) {
    seed = seed * 1103515245u + 12345u;
    const micros_t delay = 150 + static_cast<micros_t>((seed >> 16) % 800);  // bus + stack delay
    gc::GateTime m;
    m.gate_time_us = gate_time(t);
    l.on_rx(rx(gate.make(m), t + delay));
  }
  const micros_t contact_local = 11'003'210;
  gc::GateEvent ev;
  ev.event = gc::Event::Contact;
  ev.value = gate_time(contact_local);
  l.on_rx(rx(gate.make(ev), contact_local + 900));
  LinkEvent e;
  ASSERT_TRUE(l.pop_event(e));
  ASSERT_EQ(e.kind, LinkEvent::Kind::Gate);
  ASSERT_TRUE(e.has_local_time);
  EXPECT_NEAR(static_cast<double>(e.local_time_us), static_cast<double>(contact_local), 1000.0);
}

TEST(GateLink, ConfigHashComparedWithGateInfo) {
  GateLink l;
  gc::Sender gate;
  EXPECT_EQ(l.config_hash_ok().error(), LinkError::NoAnswer);
  gc::GateInfo info;
  info.page = gc::InfoPage::ConfigHash;
  info.value = l.expected_hash();
  l.on_rx(rx(gate.make(info), 10));
  EXPECT_TRUE(l.config_hash_ok().value());
  info.value ^= 1;
  l.on_rx(rx(gate.make(info), 20));
  EXPECT_FALSE(l.config_hash_ok().value());
}

TEST(GateLink, CommandsCarryHashAndConfirmationAndGetAnswers) {
  LinkConfig cfg;
  cfg.send_heartbeat = false;
  GateLink l(cfg);
  gc::Sender gate;
  hear_gate_time(l, gate, 1'000'000, 0);
  l.arm(0);
  auto frames = poll_all(l, 0);
  ASSERT_EQ(frames.size(), 1u);
  auto cmd = gate_decode<gc::GateCommand>(frames[0], 1'000'000);
  ASSERT_TRUE(cmd.has_value());
  EXPECT_EQ(cmd->command, gc::Command::Arm);
  EXPECT_EQ(cmd->arg, gc::config_hash(gc::default_params()));
  EXPECT_EQ(l.command_result().state, CommandResult::State::Pending);
  gc::GateEvent ack;
  ack.event = gc::Event::CommandAck;
  ack.detail = static_cast<std::uint8_t>(gc::Command::Arm);
  l.on_rx(rx(gate.make(ack), 100));
  EXPECT_EQ(l.command_result().state, CommandResult::State::Acked);

  l.release(200);
  frames = poll_all(l, 200);
  cmd = gate_decode<gc::GateCommand>(frames.at(0), 1'000'200);
  ASSERT_TRUE(cmd.has_value());
  EXPECT_EQ(cmd->arg, gc::release_code(l.expected_hash()));
  gc::GateEvent rej;
  rej.event = gc::Event::CommandReject;
  rej.detail = static_cast<std::uint8_t>(gc::Command::Release);
  rej.value = static_cast<std::uint32_t>(gc::RejectReason::PhaseForbids);
  l.on_rx(rx(gate.make(rej), 300));
  EXPECT_EQ(l.command_result().state, CommandResult::State::Rejected);
  EXPECT_EQ(l.command_result().reason, gc::RejectReason::PhaseForbids);
}

// Requests carry the gate clock as extrapolated from the last GateTime, strictly increasing;
// a burst waits while it would lead the gate clock by more than the gate allows; after a gate
// reboot nothing goes out until its new clock is known.
TEST(GateLink, RequestsStampedWithTheGateClockAndPaced) {
  LinkConfig cfg;
  cfg.send_heartbeat = false;
  GateLink l(cfg);
  gc::Sender gate;
  l.command(gc::Command::Tare, 0, 0);
  EXPECT_TRUE(poll_all(l, 0).empty());
  EXPECT_GT(l.next_deadline_us(), 0);  // waiting for GateTime: no busy loop
  const micros_t tick = micros_t{1} << gc::kFreshnessShift;
  const std::uint32_t g0 = 3052u << gc::kFreshnessShift;  // 50.004 s, the start of a tick
  hear_gate_time(l, gate, g0 - 50'000, 1'000);
  // 50 ms later the link's estimate of the gate clock is g0.
  auto frames = poll_all(l, 51'000);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].data[gc::kFreshnessByte], gc::freshness_at(g0) & 0xFF);
  EXPECT_TRUE(gate_decode<gc::GateCommand>(frames[0], g0).has_value());
  // Ten commands in the same instant: six go (FV +1 each, up to the lead allowance of six ticks
  // over the one just used), the rest follow as the gate clock moves on.
  for (int i = 0; i < 10; ++i) l.command(gc::Command::Tare, 0, 51'000);
  frames = poll_all(l, 51'000);
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(gc::kFreshnessMaxLead));
  std::uint16_t prev = gc::freshness_at(g0);
  for (const auto& f : frames) {
    auto c = gate_decode<gc::GateCommand>(f, g0);
    ASSERT_TRUE(c.has_value());
    EXPECT_EQ(gc::freshness_diff(c->freshness, prev), 1);
    prev = c->freshness;
  }
  EXPECT_EQ(poll_all(l, 51'000 + tick / 2).size(), 0u);
  EXPECT_EQ(poll_all(l, 51'000 + 3 * tick).size(), 3u);
  // The gate reboots (one Tare still queued): its clock restarts, so do our FVs.
  gc::Sender rebooted;
  gc::GateEvent boot;
  boot.event = gc::Event::Boot;
  l.on_rx(rx(rebooted.make(boot), 200'000));
  l.command(gc::Command::RequestInfo, 0, 200'000);
  EXPECT_TRUE(poll_all(l, 200'000).empty());
  hear_gate_time(l, rebooted, 30'000, 201'000);
  frames = poll_all(l, 201'000);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].data[gc::kFreshnessByte], gc::freshness_at(30'000) & 0xFF);
  for (const auto& f : frames) EXPECT_TRUE(gate_decode<gc::GateCommand>(f, 30'000).has_value());
}

TEST(GateLink, GateRebootRestartsCounterTracking) {
  GateLink l;
  gc::Sender gate;
  for (int i = 0; i < 5; ++i) l.on_rx(rx(gate.make(status(gc::GateState::Open)), 1000 * i));
  gc::Sender rebooted;  // counters start at 0 again
  gc::GateEvent boot;
  boot.event = gc::Event::Boot;
  l.on_rx(rx(rebooted.make(boot), 10'000));
  for (int i = 0; i < 3; ++i) l.on_rx(rx(rebooted.make(status(gc::GateState::Open)), 11'000 + i));
  EXPECT_EQ(l.rx_counters().stale_counter, 0u);
  EXPECT_EQ(l.counters().gate_reboots, 1u);
}

TEST(GateLink, BusReportsCountedAndQueued) {
  GateLink l;
  RxItem off;
  off.kind = RxItem::Kind::BusOff;
  off.rx_time_us = 5;
  l.on_rx(off);
  RxItem err;
  err.kind = RxItem::Kind::BusError;
  err.error_class = 0x4;
  l.on_rx(err);
  EXPECT_EQ(l.counters().bus_off, 1u);
  EXPECT_EQ(l.counters().bus_errors, 1u);
  LinkEvent e;
  ASSERT_TRUE(l.pop_event(e));
  EXPECT_EQ(e.kind, LinkEvent::Kind::BusOff);
  ASSERT_TRUE(l.pop_event(e));
  EXPECT_EQ(e.kind, LinkEvent::Kind::BusError);
  EXPECT_EQ(e.error_class, 0x4u);
}

}  // namespace
}  // namespace airdock::gatelink
