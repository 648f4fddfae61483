// SPDX-License-Identifier: MIT
// OnboardCore as a timeline: PX4 heartbeats, the operator's start (waiting for preflight: no
// setpoint, no mode request before it passes), abort; then the same records fed to a second core
// give byte-identical outputs (the replay property).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>

#include "airdock/app/onboard_core.hpp"
#include "airdock/io/mavlink_messages.hpp"
#include "airdock/io/ubx.hpp"
#include "airdock/le_bytes.hpp"

using namespace airdock;
using namespace airdock::app;
namespace mav = airdock::io::mavlink;

namespace {
OnboardConfig config() {
  auto c = parse_config(R"(
vehicle: {autopilot: px4}
origin: {lat_deg: 40.82, lon_deg: -96.70, height_m: 350}
devices: {autopilot: "udp:0.0.0.0:14540"}
)");
  EXPECT_TRUE(c) << c.error().message;
  return *c;
}

template <typename T>
Record frame(const T& m, micros_t t, mav::Sender& s) {
  std::array<std::uint8_t, mav::kMaxFrameLen> b{};
  const std::size_t n = s.encode(m, b);
  return Record{RecordKind::AutopilotRx, t,
                std::vector<std::uint8_t>(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(n))};
}

std::vector<mav::Frame> frames_of(const std::vector<std::uint8_t>& bytes) {
  mav::FrameParser p;
  p.feed(bytes);
  std::vector<mav::Frame> out;
  while (auto r = p.next())
    if (r->has_value()) out.push_back(r->value());
  return out;
}

// A scripted session: records plus tick times.
std::vector<Record> session() {
  std::vector<Record> recs;
  mav::Sender px4(1, 1);
  recs.push_back(Record{RecordKind::Config, 0, {}});
  std::uint32_t mode = 3;
  for (micros_t t = 1'000'000; t < 5'000'000; t += 20'000) {
    if (t % 500'000 == 0) {
      if (t == 3'000'000) mode = 6;  // the vehicle reports OFFBOARD
      if (t == 4'500'000) mode = 3;  // the pilot flips back to POSCTL
      recs.push_back(frame(mav::Heartbeat{2, 12, 129, mode << 16, 4, 3}, t + 100, px4));
    }
    mav::HighresImu imu;
    imu.time_usec = static_cast<std::uint64_t>(t);
    imu.zacc = -9.8F;
    recs.push_back(frame(imu, t + 200, px4));
    if (t == 1'200'000)
      recs.push_back(Record{RecordKind::CommandRx, t + 300, {'s', 't', 'a', 'r', 't', '\n'}});
    if (t == 2'000'000) {
      io::ubx::NavPvt p;
      p.itow_ms = 1000;
      p.flags = 0x83;
      p.lat_e7 = 408'200'000;
      p.lon_e7 = -967'000'000;
      p.height_mm = 360'000;
      p.h_acc_mm = 14;
      p.v_acc_mm = 20;
      recs.push_back(Record{RecordKind::GnssRx, t + 400, io::ubx::encode(p)});
    }
    recs.push_back(Record{RecordKind::Tick, t + 1000, {}});
  }
  return recs;
}
}  // namespace

// The session's start comes while preflight cannot pass (one float-less fix, no leader, no gate,
// no camera): nothing streams, no mode is requested, nothing engages, even when the vehicle
// reports OFFBOARD by itself (issue 14). The engagement after a passed preflight (stream, then
// the request) is sil_dock_onboard's (docs/sil.md) and the Sequencer's (io_autopilot_test).
TEST(OnboardCore, NothingStreamsOrEngagesBeforePreflightPasses) {
  OnboardCore core(config());
  ASSERT_TRUE(core.ok());
  micros_t first_setpoint = -1, mode_request = -1;
  bool engaged = false, takeover = false;
  for (const Record& r : session()) {
    if (r.kind != RecordKind::Tick) {
      core.on_record(r);
      continue;
    }
    const TickResult res = core.tick(r.t_us);
    for (const mav::Frame& f : frames_of(res.to_autopilot)) {
      if (f.msgid == mav::SetAttitudeTarget::kId && first_setpoint < 0) first_setpoint = r.t_us;
      if (f.msgid == mav::CommandLong::kId && mode_request < 0) {
        const auto c = mav::decode<mav::CommandLong>(f).value();
        EXPECT_EQ(c.command, 176);
        EXPECT_EQ(c.param[1], 6.0F);
        mode_request = r.t_us;
      }
    }
    engaged = engaged || res.link_state == io::autopilot::Sequencer::State::Engaged;
    takeover = takeover || res.events.pilot_takeover;
  }
  EXPECT_EQ(first_setpoint, -1);
  EXPECT_EQ(mode_request, -1);
  EXPECT_FALSE(engaged);
  EXPECT_FALSE(takeover);
  EXPECT_EQ(core.counters().own_fixes, 1U);
  EXPECT_GT(core.counters().imu, 100U);
}

TEST(OnboardCore, ReplayOfTheSameRecordsIsBitIdentical) {
  std::string a, b;
  for (std::string* out : {&a, &b}) {
    OnboardCore core(config());
    for (const Record& r : session()) {
      if (r.kind == RecordKind::Tick)
        *out += csv_line(r.t_us, core.tick(r.t_us));
      else
        core.on_record(r);
    }
  }
  EXPECT_GT(a.size(), 10000U);
  EXPECT_EQ(a, b);
}

// Engagement (issue 14): a start while preflight fails (no GNSS, no gate, no camera here)
// streams nothing and requests no mode; after kStartWaitUs it is refused with its reason. An
// abort before the engagement leaves the pilot's mode alone (no hold command), and a start after
// the abort is refused: the mission ended.
TEST(OnboardCore, StartWhilePreflightFailsStreamsNothingAndIsRefused) {
  OnboardCore core(config());
  mav::Sender px4(1, 1);
  core.on_record(frame(mav::Heartbeat{2, 12, 129, 3U << 16, 4, 3}, 0, px4));
  core.on_record(Record{RecordKind::CommandRx, 10, {'s', 't', 'a', 'r', 't'}});
  std::vector<std::string> said;
  int setpoints = 0, mode_commands = 0;
  for (micros_t t = 20; t < 6'000'000; t += 10'000) {
    if (t % 500'000 < 10'000)
      core.on_record(frame(mav::Heartbeat{2, 12, 129, 3U << 16, 4, 3}, t - 1, px4));
    const TickResult r = core.tick(t);
    setpoints += r.sent_setpoint;
    for (const auto& f : frames_of(r.to_autopilot)) {
      if (f.msgid == mav::SetAttitudeTarget::kId) ++setpoints;
      if (f.msgid == mav::CommandLong::kId) ++mode_commands;
    }
    said.insert(said.end(), r.operator_messages.begin(), r.operator_messages.end());
  }
  EXPECT_EQ(setpoints, 0);
  EXPECT_EQ(mode_commands, 0);
  ASSERT_GE(said.size(), 2U);
  EXPECT_EQ(said[0], "operator: start (waiting for preflight)");
  EXPECT_NE(std::find(said.begin(), said.end(),
                      "operator: start refused: preflight has not passed in 5 s (own_fix_lost)"),
            said.end())
      << said.back();
  core.on_record(Record{RecordKind::CommandRx, 6'000'010, {'a', 'b', 'o', 'r', 't'}});
  TickResult r = core.tick(6'000'020);
  EXPECT_FALSE(r.sent_setpoint);
  for (const auto& f : frames_of(r.to_autopilot)) EXPECT_NE(f.msgid, mav::CommandLong::kId);
  core.on_record(Record{RecordKind::CommandRx, 6'000'030, {'s', 't', 'a', 'r', 't'}});
  r = core.tick(6'000'040);
  ASSERT_FALSE(r.operator_messages.empty());
  EXPECT_EQ(r.operator_messages[0].rfind("operator: start refused: the mission ended", 0), 0U)
      << r.operator_messages[0];
  core.on_record(Record{RecordKind::CommandRx, 6'000'050, {'x'}});
  EXPECT_EQ(core.counters().unknown_commands, 1U);
}

TEST(OnboardCore, ArduPilotEulerAttitudeSetsTheHeading) {
  auto c = parse_config(R"(
vehicle: {autopilot: ardupilot}
origin: {lat_deg: 40.82, lon_deg: -96.70, height_m: 350}
devices: {autopilot: "udp:0.0.0.0:14550"}
)");
  ASSERT_TRUE(c);
  OnboardCore core(*c);
  mav::Sender apm(1, 1);
  mav::Heartbeat hb{2, 3, 129, 5, 4, 3};  // ArduCopter LOITER
  core.on_record(frame(hb, 0, apm));
  core.on_record(frame(mav::Attitude{10, 0.0F, 0.0F, 1.0F, 0, 0, 0}, 5, apm));  // yaw 1 rad
  core.on_record(Record{RecordKind::CommandRx, 10, {'s', 't', 'a', 'r', 't'}});
  const TickResult r = core.tick(20);
  // No placeholder setpoint (preflight has not passed); the attitude is the vehicle's heading:
  // q = (cos 0.5, 0, 0, sin 0.5).
  EXPECT_FALSE(r.sent_setpoint);
  EXPECT_NEAR(r.attitude.w(), std::cos(0.5), 1e-6);
  EXPECT_NEAR(r.attitude.z(), std::sin(0.5), 1e-6);
}

namespace {
// The ground station (sysid 255, QGroundControl's compid 190), its commands routed by the
// autopilot.
mav::CommandLong gcs_command(std::uint16_t command, std::uint8_t target_compid) {
  mav::CommandLong c;
  c.target_system = 1;  // the vehicle's, which the companion shares
  c.target_component = target_compid;
  c.command = command;
  return c;
}
std::vector<mav::CommandAck> acks_of(const TickResult& r) {
  std::vector<mav::CommandAck> out;
  for (const auto& f : frames_of(r.to_autopilot))
    if (f.msgid == mav::CommandAck::kId) out.push_back(mav::decode<mav::CommandAck>(f).value());
  return out;
}
std::vector<mav::Statustext> texts_of(const TickResult& r) {
  std::vector<mav::Statustext> out;
  for (const auto& f : frames_of(r.to_autopilot))
    if (f.msgid == mav::Statustext::kId) out.push_back(mav::decode<mav::Statustext>(f).value());
  return out;
}
}  // namespace

TEST(OnboardCore, GroundStationStartsAndAbortsByMavlinkCommand) {
  OnboardCore core(config());
  mav::Sender px4(1, 1), gcs(255, 190);
  core.on_record(frame(mav::Heartbeat{2, 12, 129, 3U << 16, 4, 3}, 0, px4));
  // Addressed to another component: not ours, no answer.
  core.on_record(frame(gcs_command(300, 1), 5, gcs));
  TickResult r = core.tick(8);
  EXPECT_FALSE(r.sent_setpoint);
  EXPECT_TRUE(acks_of(r).empty());
  // MAV_CMD_MISSION_START to the companion: start (waiting for preflight: nothing streams yet),
  // acknowledged to the sender.
  core.on_record(frame(gcs_command(300, 191), 10, gcs));
  r = core.tick(20);
  EXPECT_FALSE(r.sent_setpoint);
  auto acks = acks_of(r);
  ASSERT_EQ(acks.size(), 1U);
  EXPECT_EQ(acks[0].command, 300);
  EXPECT_EQ(acks[0].result, 0);  // ACCEPTED
  EXPECT_EQ(acks[0].target_system, 255);
  EXPECT_EQ(acks[0].target_component, 190);
  // An unsupported command to every component (compid 0) is answered UNSUPPORTED.
  core.on_record(frame(gcs_command(400, 0), 25, gcs));
  acks = acks_of(core.tick(30));
  ASSERT_EQ(acks.size(), 1U);
  EXPECT_EQ(acks[0].result, 3);
  // MAV_CMD_DO_GO_AROUND: abort; not engaged yet, so no hold command (the pilot's mode stays).
  core.on_record(frame(gcs_command(191, 191), 35, gcs));
  r = core.tick(40);
  EXPECT_FALSE(r.sent_setpoint);
  for (const auto& f : frames_of(r.to_autopilot)) EXPECT_NE(f.msgid, mav::CommandLong::kId);
  ASSERT_EQ(acks_of(r).size(), 1U);
  EXPECT_EQ(acks_of(r)[0].command, 191);
  // A start after the abort is denied: the mission ended.
  core.on_record(frame(gcs_command(300, 191), 45, gcs));
  acks = acks_of(core.tick(50));
  ASSERT_EQ(acks.size(), 1U);
  EXPECT_EQ(acks[0].result, 2);  // DENIED
  EXPECT_EQ(core.counters().mavlink_commands, 4U);
}

TEST(OnboardCore, OperatorMessagesReachTheGroundStationAsStatustext) {
  OnboardCore core(config());
  mav::Sender px4(1, 1);
  core.on_record(frame(mav::Heartbeat{2, 12, 129, 3U << 16, 4, 3}, 0, px4));
  core.on_record(Record{RecordKind::CommandRx, 10, {'s', 't', 'a', 'r', 't'}});
  TickResult r = core.tick(20);
  auto texts = texts_of(r);
  ASSERT_EQ(texts.size(), 1U);
  EXPECT_EQ(texts[0].view(), "airdock: operator: start (waiting for preflight)");
  EXPECT_EQ(texts[0].severity, 5);  // NOTICE
  EXPECT_EQ(texts[0].id, 0);        // one chunk
  ASSERT_EQ(r.operator_messages.size(), 1U);
  EXPECT_EQ(r.operator_messages[0], "operator: start (waiting for preflight)");
  // A long text goes in 50-character chunks with one id; the last holds the NUL.
  const std::string junk = "a-very-long-operator-command-that-nobody-knows";
  core.on_record(Record{RecordKind::CommandRx, 30, {junk.begin(), junk.end()}});
  texts = texts_of(core.tick(40));
  ASSERT_EQ(texts.size(), 2U);
  EXPECT_NE(texts[0].id, 0);
  EXPECT_EQ(texts[0].id, texts[1].id);
  EXPECT_EQ(texts[0].chunk_seq, 0);
  EXPECT_EQ(texts[1].chunk_seq, 1);
  EXPECT_EQ(texts[0].view().size(), 50U);
  const std::string whole = std::string(texts[0].view()) + std::string(texts[1].view());
  EXPECT_EQ(whole,
            "airdock: operator: unknown command '" + junk.substr(0, 32) + "' (start | abort)");
  EXPECT_EQ(texts[0].severity, 4);  // WARNING
  // The autopilot's own STATUSTEXT is shown to the operator but not echoed back.
  core.on_record(frame(mav::Statustext::make(6, "Takeoff detected"), 50, px4));
  r = core.tick(60);
  EXPECT_TRUE(texts_of(r).empty());
  ASSERT_EQ(r.operator_messages.size(), 1U);
  EXPECT_EQ(r.operator_messages[0], "autopilot: Takeoff detected");
}

namespace {
OnboardConfig signed_config() {
  OnboardConfig c = config();
  c.signing_key_file = "(in memory)";
  io::mavlink::SigningKey k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(0x40 + i);
  c.signing_key = k;
  c.signing_link_id = 9;
  return c;
}
Record wall_clock_record(micros_t t, std::int64_t unix_us) {
  std::vector<std::uint8_t> b;
  airdock::le::put(b, static_cast<std::uint64_t>(unix_us), 8);
  return Record{RecordKind::WallClock, t, b};
}
}  // namespace

TEST(OnboardCore, SigningRefusesUnsignedReplayedStaleForeignKeyAndForeignIdCommands) {
  const OnboardConfig cfg = signed_config();
  OnboardCore core(cfg);
  const std::int64_t unix0 = 1'766'000'000'000'000;  // 2025-12-17, Unix us
  core.on_record(wall_clock_record(0, unix0));
  mav::Sender px4(1, 1);
  core.on_record(frame(mav::Heartbeat{2, 12, 129, 3U << 16, 4, 3}, 0, px4));
  const std::uint64_t ts0 = mav::signing_timestamp(unix0);
  mav::Signer gcs_key(*cfg.signing_key, 1);
  mav::Sender gcs(255, 190);
  gcs.set_signer(&gcs_key);
  (void)core.tick(1);  // our clock: ts0

  // Unsigned start: dropped, no ACK, counted; the operator is told.
  mav::Sender plain(255, 190);
  core.on_record(frame(gcs_command(300, 191), 5, plain));
  TickResult r = core.tick(10);
  EXPECT_FALSE(r.sent_setpoint);
  EXPECT_TRUE(acks_of(r).empty());
  ASSERT_FALSE(r.operator_messages.empty());
  EXPECT_NE(r.operator_messages.back().find("command refused, unsigned"), std::string::npos);
  // Signed with the key, timestamp now: accepted and acknowledged (signed).
  gcs_key.set_time(ts0 + 1);
  const Record start = frame(gcs_command(300, 191), 15, gcs);
  core.on_record(start);
  r = core.tick(20);
  ASSERT_EQ(acks_of(r).size(), 1U);
  EXPECT_EQ(acks_of(r)[0].result, 0);  // ACCEPTED (the start then waits for preflight)
  for (const auto& f : frames_of(r.to_autopilot)) EXPECT_TRUE(f.signed_frame) << f.msgid;
  // The same frame again (a replay by someone who recorded it): refused.
  core.on_record(start);
  EXPECT_TRUE(acks_of(core.tick(30)).empty());
  // Another key.
  io::mavlink::SigningKey other{};
  mav::Signer wrong(other, 1);
  wrong.set_time(ts0 + 5);
  mav::Sender spoof(255, 190);
  spoof.set_signer(&wrong);
  core.on_record(frame(gcs_command(191, 191), 35, spoof));
  EXPECT_TRUE(acks_of(core.tick(40)).empty());
  // A new stream (link 2) more than a minute older than our clock: stale.
  mav::Signer old(*cfg.signing_key, 2);
  old.set_time(ts0 - mav::kOneMinuteTs - 100);
  mav::Sender late(255, 190);
  late.set_signer(&old);
  core.on_record(frame(gcs_command(191, 191), 45, late));
  EXPECT_TRUE(acks_of(core.tick(50)).empty());
  // Properly signed, but from another system: DENIED (2) and counted.
  mav::Signer third(*cfg.signing_key, 3);
  third.set_time(ts0 + 10);
  mav::Sender intruder(42, 190);
  intruder.set_signer(&third);
  core.on_record(frame(gcs_command(191, 191), 55, intruder));
  const auto denied = acks_of(core.tick(60));
  ASSERT_EQ(denied.size(), 1U);
  EXPECT_EQ(denied[0].result, 2);
  const SecurityCounters s = core.security();
  EXPECT_TRUE(s.signing);
  EXPECT_EQ(s.unsigned_frames, 1U);
  EXPECT_EQ(s.replayed, 1U);
  EXPECT_EQ(s.bad_signature, 1U);
  EXPECT_EQ(s.stale, 1U);
  EXPECT_EQ(s.foreign_id, 1U);
  EXPECT_EQ(s.accepted, 2U);  // the start and the intruder's (signature fine, id not)
  EXPECT_EQ(core.counters().mavlink_commands, 6U);
  // A flood of forged commands: every one counted, the operator told once a second.
  std::size_t told = 0;
  for (int i = 0; i < 50; ++i) {
    core.on_record(frame(gcs_command(300, 191), 2'000'000 + 20'000 * i, plain));
    for (const auto& m : core.tick(2'000'010 + 20'000 * i).operator_messages)
      told += m.find("refused") != std::string::npos;
  }
  EXPECT_EQ(core.security().unsigned_frames, 51U);
  EXPECT_EQ(told, 1U);  // 50 in one second
}

TEST(OnboardCore, UnsignedSetupRefusesForeignIdsToo) {
  OnboardCore core(config());  // no key: signing off, ids still checked (255/190 by default)
  mav::Sender px4(1, 1), other(7, 1);
  core.on_record(frame(mav::Heartbeat{2, 12, 129, 3U << 16, 4, 3}, 0, px4));
  core.on_record(frame(gcs_command(300, 191), 5, other));
  TickResult r = core.tick(10);
  EXPECT_FALSE(r.sent_setpoint);
  ASSERT_EQ(acks_of(r).size(), 1U);
  EXPECT_EQ(acks_of(r)[0].result, 2);
  EXPECT_EQ(core.security().foreign_id, 1U);
  EXPECT_FALSE(core.security().signing);
}

TEST(OnboardCore, AutopilotClockAndValuesForItsLog) {
  OnboardCore core(config());
  mav::Sender px4(1, 1);
  core.on_record(frame(mav::Heartbeat{2, 12, 129, 3U << 16, 4, 3}, 0, px4));
  // The autopilot booted at our 5.000 s: messages arrive 2..4 ms after their time_boot_ms.
  core.on_record(frame(mav::SystemTime{1'766'000'010'000'000ULL, 10'000}, 15'003'000, px4));
  mav::AttitudeQuaternion a;
  a.time_boot_ms = 10'100;
  a.q1 = 1;
  core.on_record(frame(a, 15'102'000, px4));
  const auto& c = core.autopilot_clock();
  EXPECT_EQ(c.boot_local_us, 5'002'000);  // the least delayed message
  EXPECT_EQ(c.unix_at_boot_us, 1'766'000'000'000'000LL);
  // A reboot (time_boot_ms back to 50): the boot instant starts again.
  a.time_boot_ms = 50;
  core.on_record(frame(a, 20'051'000, px4));
  EXPECT_EQ(core.autopilot_clock().boot_local_us, 20'001'000);
  // Every 0.2 s the mission phase and key estimates go to the autopilot's log.
  int nvf = 0, vect = 0;
  std::set<std::string> names;
  for (micros_t t = 20'100'000; t < 21'100'000; t += 20'000)
    for (const auto& f : frames_of(core.tick(t).to_autopilot)) {
      if (f.msgid == mav::NamedValueFloat::kId) {
        ++nvf;
        const auto m = mav::decode<mav::NamedValueFloat>(f).value();
        names.insert(std::string(m.name.data(), strnlen(m.name.data(), 10)));
      }
      if (f.msgid == mav::DebugVect::kId) ++vect;
    }
  EXPECT_EQ(nvf, 5 * 3);   // 1 s at 5 Hz: ad_phase, ad_attempt, ad_tf_s
  EXPECT_EQ(vect, 5 * 3);  // ad_bar, ad_aim, ad_gate
  EXPECT_EQ(names, (std::set<std::string>{"ad_phase", "ad_attempt", "ad_tf_s"}));
}
