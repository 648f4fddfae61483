// SPDX-License-Identifier: MIT
// GateNode over the host HAL, spoken to through gatecan frames only (as the onboard side does):
// boot and info, ARM with the hash, contact -> closed, the latch across a watchdog reset,
// release rules, every rejected-frame class counted, parameters only while OPEN, calibration in
// flash, bus-off, heartbeat loss, the u32 clock wrap, the bench variant and the flight build's
// refusal of injected samples, and common/'s golden vectors decoded by the firmware.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "gate/gate_host.hpp"
#include "gatecan/gatecan.hpp"

namespace airdock::gate::host {
namespace {

namespace gc = airdock::gatecan;

// The onboard side of the link, for tests: stamps O2G frames, judges and decodes G2O frames.
struct Onboard {
  gc::Sender tx;
  gc::Receiver rx{gc::Direction::GateToOnboard};
  std::vector<gc::GateEvent> events;
  std::vector<gc::GateStatus> status;
  std::vector<gc::GateTime> times;
  std::vector<gc::ParamAck> acks;
  std::vector<gc::GateInfo> info;
  std::vector<gc::GateCounters> counters;
  int rejected_by_onboard = 0;

  void drain(GateHost& g) {
    gc::CanFrame f;
    while (g.pop_tx(f)) {
      if (rx.accept(f, g.now_us()) != gc::Verdict::Accepted) {
        ++rejected_by_onboard;
        continue;
      }
      switch (static_cast<gc::MsgId>(f.id)) {
        case gc::MsgId::GateEvent:
          events.push_back(*gc::decode<gc::GateEvent>(f));
          break;
        case gc::MsgId::GateStatus:
          status.push_back(*gc::decode<gc::GateStatus>(f));
          break;
        case gc::MsgId::GateTime:
          times.push_back(*gc::decode<gc::GateTime>(f));
          break;
        case gc::MsgId::ParamAck:
          acks.push_back(*gc::decode<gc::ParamAck>(f));
          break;
        case gc::MsgId::GateInfo:
          info.push_back(*gc::decode<gc::GateInfo>(f));
          break;
        case gc::MsgId::GateCounters:
          counters.push_back(*gc::decode<gc::GateCounters>(f));
          break;
        default:
          break;
      }
    }
  }
  const gc::GateEvent* find(gc::Event e) const {
    for (const auto& x : events) {
      if (x.event == e) return &x;
    }
    return nullptr;
  }
  int count(gc::Event e) const {
    int n = 0;
    for (const auto& x : events) n += x.event == e ? 1 : 0;
    return n;
  }
  void command(GateHost& g, gc::Command c, std::uint32_t arg = 0) {
    g.push_rx(tx.make(gc::GateCommand{c, 0, arg}, g.now_us32()));
  }
  void heartbeat(GateHost& g, gc::MissionPhase p) {
    g.push_rx(tx.make(gc::OnboardHeartbeat{p, 0, 0}));
  }
};

std::uint32_t default_hash() {
  return gc::config_hash(gc::default_params());
}

// Steps the gate for `ms` with a 10 Hz heartbeat in `phase`, draining its frames.
void run(GateHost& g, Onboard& ob, int ms, gc::MissionPhase phase = gc::MissionPhase::Approach,
         bool heartbeat = true) {
  for (int i = 0; i < ms; ++i) {
    if (heartbeat && (g.now_us() / 1000) % 100 == 0) ob.heartbeat(g, phase);
    g.step();
    ob.drain(g);
  }
}

GateHost make_gate(bool bench = false, micros_t start_us = 1'000) {
  GateHostOptions o;
  o.bench_build = bench;
  o.start_us = start_us;
  return GateHost(o);
}

TEST(Node, BootSendsBootEventInfoAndStatus) {
  GateHost g = make_gate();
  Onboard ob;
  run(g, ob, 400);
  ASSERT_NE(ob.find(gc::Event::Boot), nullptr);
  EXPECT_EQ(ob.info.size(), static_cast<std::size_t>(gc::InfoPage::Count));
  bool hash_seen = false, clock_seen = false;
  for (const auto& i : ob.info) {
    if (i.page == gc::InfoPage::ConfigHash) hash_seen = i.value == default_hash();
    // The host gate reports the design clock: 168 MHz from the crystal, no fallback.
    if (i.page == gc::InfoPage::Clock) clock_seen = i.value == 168'000'000u && i.extra == 0;
  }
  EXPECT_TRUE(hash_seen);
  EXPECT_TRUE(clock_seen);
  // 50 Hz status and time frames, and the gate's own frames pass the onboard Receiver.
  EXPECT_NEAR(static_cast<double>(ob.status.size()), 20.0, 1.0);
  EXPECT_EQ(ob.status.size(), ob.times.size());
  EXPECT_EQ(ob.rejected_by_onboard, 0);
  EXPECT_EQ(ob.status.back().state, gc::GateState::Open);
  EXPECT_FALSE(ob.counters.empty());
}

TEST(Node, ArmContactClosedOverCan) {
  GateHost g = make_gate();
  Onboard ob;
  run(g, ob, 400);
  ob.command(g, gc::Command::Arm, default_hash() ^ 1u);
  run(g, ob, 5);
  const gc::GateEvent* rej = ob.find(gc::Event::CommandReject);
  ASSERT_NE(rej, nullptr);
  EXPECT_EQ(rej->value, static_cast<std::uint32_t>(gc::RejectReason::HashMismatch));
  ob.command(g, gc::Command::Arm, default_hash());
  run(g, ob, 5);
  ASSERT_NE(ob.find(gc::Event::CommandAck), nullptr);
  EXPECT_EQ(g.node().state().state, State::kArmed);
  run(g, ob, 100);
  g.set_force_n(8.0f);
  // Step until the contact event; the same iteration must command the closed pulse.
  int guard = 0;
  while (g.node().state().state == State::kArmed && guard++ < 200) {
    g.step();
  }
  EXPECT_EQ(g.node().servo_pulse_us(), 2000);
  EXPECT_EQ(g.hal().servo.pulse_us(), 2000);
  ob.drain(g);
  const gc::GateEvent* c = ob.find(gc::Event::Contact);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->value, static_cast<std::uint32_t>(g.now_us() - 1000));
  run(g, ob, 200);
  const gc::GateEvent* closed = ob.find(gc::Event::Closed);
  ASSERT_NE(closed, nullptr);
  EXPECT_EQ(closed->value, 80'000u + 20'000u);  // travel time + one 50 Hz PWM period
  EXPECT_EQ(ob.status.back().state, gc::GateState::Closed);
}

// bxCAN's three transmit mailboxes (RM0090 §32.7.1), draining at 1 Mbit/s: the boot iteration
// (Boot event, six GateInfo pages, GateStatus, GateTime) and the contact iteration lose nothing,
// every frame arrives in order (the receiver sees no counter gap) within a few iterations.
TEST(Node, ThreeMailboxesLoseNothing) {
  GateHost g = make_gate();
  g.hal().can.tx_mailboxes = 3;
  Onboard ob;
  g.step();
  EXPECT_LE(g.hal().can.from_gate.size(), 3u);  // the chip takes three frames at once
  run(g, ob, 400);
  ASSERT_NE(ob.find(gc::Event::Boot), nullptr);
  EXPECT_EQ(ob.info.size(), static_cast<std::size_t>(gc::InfoPage::Count));
  ob.command(g, gc::Command::Arm, default_hash());
  run(g, ob, 100);
  ASSERT_EQ(g.node().state().state, State::kArmed);
  g.set_force_n(8.0f);
  run(g, ob, 300);
  ASSERT_NE(ob.find(gc::Event::Contact), nullptr);
  ASSERT_NE(ob.find(gc::Event::Closed), nullptr);
  EXPECT_EQ(g.node().counters().tx_dropped, 0u);
  EXPECT_EQ(ob.rejected_by_onboard, 0);
  EXPECT_EQ(ob.rx.counters().lost_frames, 0u);
}

TEST(Node, LatchSurvivesWatchdogResetAndReleaseRules) {
  GateHost g = make_gate();
  Onboard ob;
  run(g, ob, 400);
  ob.command(g, gc::Command::ManualClose);
  run(g, ob, 200);
  ASSERT_EQ(g.node().state().state, State::kClosed);
  EXPECT_TRUE(g.hal().backup_latched);
  g.watchdog_reset();
  Onboard ob2;
  g.step();  // first iteration after the reset
  EXPECT_EQ(g.node().state().state, State::kClosed);
  EXPECT_EQ(g.hal().servo.pulse_us(), 2000);
  ob2.drain(g);
  ASSERT_NE(ob2.find(gc::Event::Boot), nullptr);
  EXPECT_EQ(ob2.find(gc::Event::Boot)->value, 1u << 3);  // IWDG
  run(g, ob2, 30, gc::MissionPhase::Approach, false);
  EXPECT_TRUE(ob2.status.back().flags &
              (1u << static_cast<unsigned>(gc::StatusFlag::ResumedClosed)));
  // Heartbeat lost: reported, never moves the servo.
  run(g, ob2, 700, gc::MissionPhase::Approach, false);
  EXPECT_EQ(ob2.count(gc::Event::HeartbeatLost), 1);
  EXPECT_EQ(g.hal().servo.pulse_us(), 2000);
  // Release: wrong code; right code in a forbidden phase; right code in Ground.
  const std::uint32_t code = gc::release_code(default_hash());
  run(g, ob2, 150, gc::MissionPhase::Docked);
  ob2.command(g, gc::Command::Release, code ^ 7u);
  run(g, ob2, 3, gc::MissionPhase::Docked);
  ob2.command(g, gc::Command::Release, code);
  run(g, ob2, 3, gc::MissionPhase::Docked);
  int bad_conf = 0, phase = 0;
  for (const auto& e : ob2.events) {
    if (e.event != gc::Event::CommandReject) continue;
    bad_conf += e.value == static_cast<std::uint32_t>(gc::RejectReason::BadConfirmation);
    phase += e.value == static_cast<std::uint32_t>(gc::RejectReason::PhaseForbids);
  }
  EXPECT_EQ(bad_conf, 1);
  EXPECT_EQ(phase, 1);
  EXPECT_EQ(g.node().state().state, State::kClosed);
  run(g, ob2, 150, gc::MissionPhase::Ground);
  ob2.command(g, gc::Command::Release, code);
  run(g, ob2, 3, gc::MissionPhase::Ground);
  EXPECT_EQ(g.node().state().state, State::kOpen);
  EXPECT_NE(ob2.find(gc::Event::Released), nullptr);
  EXPECT_FALSE(g.hal().backup_latched);
  EXPECT_EQ(g.hal().servo.pulse_us(), 1000);
}

// Every receiver verdict class: counted, reported in GateCounters, and the gate unmoved.
TEST(Node, EveryRejectedFrameClassIsCounted) {
  GateHost g = make_gate();
  Onboard ob;
  run(g, ob, 400);
  const auto before = g.node().rx_counters();
  gc::CanFrame good = ob.tx.make(gc::GateCommand{gc::Command::ManualClose, 0, 0}, g.now_us32());
  gc::CanFrame bad_crc = good;
  bad_crc.data[0] ^= 0x5A;
  g.push_rx(bad_crc);
  gc::CanFrame short_frame = good;
  short_frame.dlc = 5;
  g.push_rx(short_frame);
  gc::CanFrame unknown = good;
  unknown.id = 0x321;
  g.push_rx(unknown);
  gc::CanFrame g2o = ob.tx.make(gc::GateStatus{});  // a G2O message sent to the gate
  g.push_rx(g2o);
  gc::CanFrame bad_version = good;
  bad_version.data[1] = static_cast<std::uint8_t>((bad_version.data[1] & 0x0F) | 0x70);
  g.push_rx(bad_version);
  gc::CanFrame bad_payload = ob.tx.make(gc::GateCommand{gc::Command::Disarm, 0, 0}, g.now_us32());
  bad_payload.data[2] = 200;  // command enum out of range, CRC recomputed
  gc::protect(bad_payload, gc::find_message(bad_payload.id)->data_id,
              gc::frame_counter(bad_payload),
              gc::reconstruct_freshness(bad_payload.data[gc::kFreshnessByte],
                                        gc::freshness_at(g.now_us32())));
  g.push_rx(bad_payload);
  run(g, ob, 3);
  // Repeated counter: the same accepted heartbeat twice.
  gc::CanFrame hb = ob.tx.make(gc::OnboardHeartbeat{gc::MissionPhase::Approach, 0, 1});
  g.push_rx(hb);
  g.push_rx(hb);
  // Stale: a counter far behind.
  gc::CanFrame stale = hb;
  gc::protect(stale, gc::find_message(stale.id)->data_id,
              static_cast<std::uint8_t>((gc::frame_counter(hb) + 8) & 0xF));
  g.push_rx(stale);
  run(g, ob, 3, gc::MissionPhase::Approach, false);
  const auto& c = g.node().rx_counters();
  EXPECT_EQ(c.bad_crc - before.bad_crc, 1u);
  EXPECT_EQ(c.wrong_dlc - before.wrong_dlc, 1u);
  EXPECT_EQ(c.unknown_id - before.unknown_id, 2u);
  EXPECT_EQ(c.bad_version - before.bad_version, 1u);
  EXPECT_EQ(c.bad_payload - before.bad_payload, 1u);
  EXPECT_EQ(c.repeated_counter - before.repeated_counter, 1u);
  EXPECT_EQ(c.stale_counter - before.stale_counter, 1u);
  EXPECT_EQ(g.node().state().state, State::kOpen);  // none of them closed the gate
  // The counters reach the onboard side.
  run(g, ob, 1000);
  bool crc_reported = false;
  for (const auto& k : ob.counters) {
    if (k.index == gc::CounterIndex::RxBadCrc && k.value >= 1) crc_reported = true;
  }
  EXPECT_TRUE(crc_reported);
}

TEST(Node, ParametersOnlyWhileOpenAndStoredInFlash) {
  GateHost g = make_gate();
  Onboard ob;
  run(g, ob, 400);
  const auto idx = static_cast<std::uint8_t>(gc::ParamIndex::ContactThreshold_mN);
  g.push_rx(ob.tx.make(gc::ParamSet{idx, 1, 2500}, g.now_us32()));
  g.push_rx(ob.tx.make(gc::ParamSet{idx, 2, 5}, g.now_us32()));  // below min
  g.push_rx(ob.tx.make(gc::ParamSet{99, 3, 1}, g.now_us32()));   // unknown index
  g.push_rx(ob.tx.make(gc::ParamGet{idx, 4}));
  run(g, ob, 3);
  ASSERT_EQ(ob.acks.size(), 4u);
  EXPECT_EQ(ob.acks[0].status, gc::ParamStatus::Ok);
  EXPECT_EQ(ob.acks[1].status, gc::ParamStatus::OutOfRange);
  EXPECT_EQ(ob.acks[2].status, gc::ParamStatus::UnknownIndex);
  EXPECT_EQ(ob.acks[3].value, 2500);
  EXPECT_FLOAT_EQ(g.node().config().threshold_n, 2.5f);
  EXPECT_EQ(g.hal().flash_writes, 1);
  // The hash changed: ARM must quote the new one.
  gc::ParamValues p = gc::default_params();
  p.set(gc::ParamIndex::ContactThreshold_mN, 2500);
  ob.command(g, gc::Command::Arm, default_hash());
  run(g, ob, 3);
  EXPECT_EQ(g.node().state().state, State::kOpen);
  ob.command(g, gc::Command::Arm, gc::config_hash(p));
  run(g, ob, 3);
  EXPECT_EQ(g.node().state().state, State::kArmed);
  g.push_rx(ob.tx.make(gc::ParamSet{idx, 5, 3000}, g.now_us32()));
  run(g, ob, 3);
  EXPECT_EQ(ob.acks.back().status, gc::ParamStatus::NotWhileArmed);
  EXPECT_EQ(g.hal().flash_writes, 1);
  // Survives a reset (flash), and a flash error is reported.
  ob.command(g, gc::Command::Disarm);
  run(g, ob, 3);
  g.watchdog_reset();
  EXPECT_FLOAT_EQ(g.node().config().threshold_n, 2.5f);
  Onboard ob2;
  run(g, ob2, 400);
  g.hal().flash_fails = true;
  g.push_rx(ob2.tx.make(gc::ParamSet{idx, 6, 2700}, g.now_us32()));
  run(g, ob2, 3);
  EXPECT_EQ(ob2.acks.back().status, gc::ParamStatus::FlashError);
  ASSERT_NE(ob2.find(gc::Event::Fault), nullptr);
  EXPECT_EQ(ob2.find(gc::Event::Fault)->detail,
            static_cast<std::uint8_t>(gc::FaultBit::FlashError));
}

TEST(Node, DriverTimeoutGoesToFault) {
  GateHost g = make_gate();
  Onboard ob;
  run(g, ob, 400);
  g.hal().inject_driver_fault = true;  // a bounded poll gave up (e.g. the ADC's EOC)
  run(g, ob, 30);
  EXPECT_EQ(g.node().state().state, State::kFault);
  EXPECT_EQ(ob.status.back().state, gc::GateState::Fault);
  EXPECT_EQ(g.hal().servo.pulse_us(), 1000);  // open stays open
  // A fault is a Fault event only: no CommandAck without a command (a fall-through once sent one).
  EXPECT_EQ(ob.count(gc::Event::CommandAck), 0);
  ob.command(g, gc::Command::ClearFault);
  run(g, ob, 300);
  EXPECT_EQ(g.node().state().state, State::kOpen);
}

TEST(Node, CorruptStoredParametersAreReportedAndDefaultsUsed) {
  GateHostOptions o;
  o.hal.loadcell.kind = LoadCellKind::kHx711_80Hz;
  GateHost probe(o);
  probe.hal().flash_has_params = true;
  probe.hal().flash_params = gc::default_params();
  probe.hal().flash_params.set(gc::ParamIndex::DebounceSamples, 0);  // below its minimum
  probe.watchdog_reset();  // the node reads the sector again
  Onboard ob;
  run(probe, ob, 5);
  const gc::GateEvent* f = ob.find(gc::Event::Fault);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->detail, static_cast<std::uint8_t>(gc::FaultBit::ConfigInvalid));
  EXPECT_EQ(probe.node().config().debounce_samples, 2);
}

TEST(Node, CalibrationWithKnownMassGoesToFlash) {
  GateHost g = make_gate();
  Onboard ob;
  run(g, ob, 400);
  ob.command(g, gc::Command::Tare);
  run(g, ob, 300);
  g.set_force_n(0.5f * 9.80665f);  // 500 g
  run(g, ob, 400);
  ob.command(g, gc::Command::Calibrate, 500'000);  // mg
  run(g, ob, 3);
  ASSERT_TRUE(g.hal().flash_has_params);
  // The source makes 1e5 counts/N: 10 nN/count.
  EXPECT_NEAR(g.hal().flash_params.get(gc::ParamIndex::CalScale_nN_per_count), 10'000, 40);
  EXPECT_NEAR(g.hal().flash_params.get(gc::ParamIndex::CalOffset_counts), 12'000,
              120);  // 16-sample mean
}

TEST(Node, BusOffIsReportedAndCountedNeverMovesServo) {
  GateHost g = make_gate();
  Onboard ob;
  run(g, ob, 400);
  ob.command(g, gc::Command::Arm, default_hash());
  run(g, ob, 5);
  g.set_bus_off(true);
  run(g, ob, 50);
  EXPECT_EQ(g.node().state().state, State::kArmed);
  EXPECT_EQ(g.hal().servo.pulse_us(), 1000);
  g.set_bus_off(false);
  run(g, ob, 5);
  ASSERT_NE(ob.find(gc::Event::Fault), nullptr);
  EXPECT_EQ(ob.find(gc::Event::Fault)->detail, static_cast<std::uint8_t>(gc::FaultBit::CanBusOff));
  EXPECT_EQ(g.node().state().bus_off_count, 1u);
  EXPECT_GT(g.node().counters().tx_dropped, 0u);
}

TEST(Node, ClockWrapDuringContact) {
  // Start 0.45 s before the u32 wrap: boot, arm and contact straddle it.
  GateHost g = make_gate(false, (micros_t{1} << 32) - 450'000);
  Onboard ob;
  run(g, ob, 400);
  ob.command(g, gc::Command::Arm, default_hash());
  run(g, ob, 40);
  g.set_force_n(8.0f);
  run(g, ob, 200);
  ASSERT_NE(ob.find(gc::Event::Closed), nullptr);
  EXPECT_EQ(ob.find(gc::Event::Closed)->value, 100'000u);
  bool wrapped = false;
  for (std::size_t i = 1; i < ob.times.size(); ++i) {
    if (ob.times[i].gate_time_us < ob.times[i - 1].gate_time_us) wrapped = true;
  }
  EXPECT_TRUE(wrapped);
  EXPECT_GT(g.node().now_us(), micros_t{1} << 32);  // extended time kept counting
}

TEST(Node, BenchBuildTakesInjectedSamplesFlightBuildRefuses) {
  for (bool bench : {true, false}) {
    GateHost g = make_gate(bench);
    Onboard ob;
    // Bench: samples only from the bus, 80 Hz.
    for (int i = 0; i < 1200; ++i) {
      if (i % 12 == 0) {
        const std::int32_t noise = (i * 37) % 200;  // a real bridge never repeats for long
        const std::int32_t counts = noise + (i < 800 ? 12'000 : 12'000 + 900'000);  // 9 N at 0.8 s
        g.push_rx(ob.tx.make(gc::BenchLoadCell{counts, static_cast<std::uint16_t>(i)}));
      }
      if (i == 450) ob.command(g, gc::Command::Arm, default_hash());
      if (i % 100 == 0) ob.heartbeat(g, gc::MissionPhase::Approach);
      g.step();
      ob.drain(g);
    }
    if (bench) {
      EXPECT_EQ(g.node().state().state, State::kClosed);
      EXPECT_NE(ob.find(gc::Event::Contact), nullptr);
      EXPECT_TRUE(ob.status.back().flags &
                  (1u << static_cast<unsigned>(gc::StatusFlag::BenchBuild)));
    } else {
      EXPECT_NE(g.node().state().state, State::kClosed);
      EXPECT_EQ(ob.find(gc::Event::Contact), nullptr);
      EXPECT_GT(g.node().counters().bench_frames_refused, 90u);
      int refused = 0;
      for (const auto& e : ob.events) {
        refused += e.event == gc::Event::CommandReject &&
                   e.value == static_cast<std::uint32_t>(gc::RejectReason::NotBenchBuild);
      }
      EXPECT_GT(refused, 90);
    }
  }
}

// common/'s golden vectors decoded by the firmware's receive path.
TEST(Node, GoldenVectorsDecodedByFirmware) {
  std::ifstream in(AIRDOCK_GOLDEN_VECTORS);
  ASSERT_TRUE(in.good()) << AIRDOCK_GOLDEN_VECTORS;
  std::string line;
  int o2g = 0;
  std::uint32_t golden_clock = 0;
  std::vector<std::string> negative, sequence;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line.rfind("@gate_time_us=", 0) == 0) {
      golden_clock = static_cast<std::uint32_t>(std::stoul(line.substr(14)));
      continue;
    }
    if (line[0] == '!') negative.push_back(line.substr(1));
    if (line[0] == '~') sequence.push_back(line.substr(1));
    if (line[0] == '!' || line[0] == '~') continue;
    const std::string dump = line.substr(0, line.find("  "));
    const std::string text = line.substr(line.find("  ") + 2);
    gc::CanFrame f;
    ASSERT_TRUE(gc::parse_candump(dump.c_str(), f)) << dump;
    char buf[160];
    ASSERT_GT(gc::to_text(f, buf, sizeof buf, gc::Freshness::at(golden_clock)), 0u);
    EXPECT_EQ(text, std::string(buf));
    const gc::MessageInfo* m = gc::find_message(f.id);
    ASSERT_NE(m, nullptr);
    if (m->direction != gc::Direction::OnboardToGate) continue;
    // A fresh gate at the vectors' gate clock accepts the frame (first frame of its ID: any
    // counter; request frames: inside the freshness window).
    GateHost g = make_gate(false, golden_clock);
    g.push_rx(f);
    g.step();
    EXPECT_EQ(g.node().rx_counters().accepted, 1u) << line;
    ++o2g;
    if (f.id == static_cast<std::uint32_t>(gc::MsgId::GateCommand) && f.data[2] == 1) {
      // Golden ARM quotes 0x12345678: wrong hash (and still booting) -> rejected.
      Onboard ob;
      ob.drain(g);
      EXPECT_NE(ob.find(gc::Event::CommandReject), nullptr);
    }
  }
  EXPECT_GE(o2g, 5);

  // Negative vectors sent to the gate: none accepted, each counted under its class.
  const auto total_rejected = [](const gc::RxCounters& c) {
    return c.unknown_id + c.wrong_dlc + c.bad_version + c.bad_crc + c.bad_payload +
           c.repeated_counter + c.stale_counter;
  };
  int to_gate = 0;
  for (const auto& l : negative) {
    gc::CanFrame f;
    ASSERT_TRUE(gc::parse_candump(l.substr(0, l.find("  ")).c_str(), f)) << l;
    const gc::MessageInfo* m = gc::find_message(f.id);
    if (m != nullptr && m->direction != gc::Direction::OnboardToGate) continue;
    GateHost g = make_gate(false, golden_clock);
    g.push_rx(f);
    g.step();
    EXPECT_EQ(g.node().rx_counters().accepted, 0u) << l;
    EXPECT_EQ(total_rejected(g.node().rx_counters()), 1u) << l;
    ++to_gate;
  }
  EXPECT_GE(to_gate, 8);

  // The sequence (replays, reordering, stale counters) through one gate, on its own clock.
  ASSERT_FALSE(sequence.empty());
  const auto first = static_cast<micros_t>(std::stoul(sequence[0]));
  GateHost g = make_gate(false, first);
  for (const auto& l : sequence) {
    const auto t = static_cast<micros_t>(std::stoul(l));
    const std::string dump = l.substr(l.find(' ') + 1, l.find("  ") - l.find(' ') - 1);
    const std::string verdict = l.substr(l.find("  ") + 2);
    gc::CanFrame f;
    ASSERT_TRUE(gc::parse_candump(dump.c_str(), f)) << l;
    if (g.now_us() < t) g.run_until(t);
    const gc::RxCounters before = g.node().rx_counters();
    g.push_rx(f);
    g.step();
    const gc::RxCounters& after = g.node().rx_counters();
    const char* got = after.accepted > before.accepted                   ? "accepted"
                      : after.repeated_counter > before.repeated_counter ? "repeated"
                      : after.stale_counter > before.stale_counter       ? "stale"
                      : after.bad_crc > before.bad_crc                   ? "bad CRC"
                                                                         : "other";
    EXPECT_EQ(verdict, got) << l;
  }
}

}  // namespace
}  // namespace airdock::gate::host
