// SPDX-License-Identifier: MIT
// The gate link against the standalone gate emulator (dock_gate_emulator) as its own process,
// over SocketCAN vcan0 (built as gatelink_vm_tests, run inside the QEMU VM, label vm) or over
// UDP on 127.0.0.1 (gatelink_udp_tests, on the host, label gate). Same test bodies for both.
// What they show: arm -> contact -> close -> latch; release refused (wrong phase, wrong code)
// then accepted; malformed frames (bad CRC, wrong DLC, unknown ID, replayed counter, unknown
// version) rejected and counted on both sides; silence detected within the heartbeat timeout on
// both sides; the gate clock offset estimated within 1 ms across the gate clock's u32 wrap;
// (CAN) a candump capture decodes to exactly what was sent.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>
#if GATELINK_TEST_CAN
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#endif

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "gatelink/link.hpp"
#include "gatelink/node.hpp"
#include "gatelink/udp.hpp"

#ifndef GATELINK_TEST_CAN
#error "define GATELINK_TEST_CAN (1: SocketCAN vcan0, 0: UDP)"
#endif
#ifndef GATELINK_EMULATOR
#error "define GATELINK_EMULATOR (path of dock_gate_emulator)"
#endif

namespace airdock::gatelink {
namespace {
namespace gc = airdock::gatecan;
using test::ChildProcess;

constexpr micros_t kSecond = 1'000'000;
// Under QEMU's TCG everything runs several times slower than on the host: waits are generous,
// and no assertion is about how long something took except the protocol's own bounds.
constexpr micros_t kWait = 5 * kSecond;
const char* const kCanIf = "vcan0";

[[maybe_unused]] std::string hex_frame(const gc::CanFrame& f) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%03X#", static_cast<unsigned>(f.id));
  std::string s = buf;
  for (int i = 0; i < f.dlc; ++i) {
    std::snprintf(buf, sizeof buf, "%02X", f.data[i]);
    s += buf;
  }
  return s;
}

// A frame of message `id` with a valid CRC for layout version `version` (the CRC of a request
// frame over the FV it was stamped with, `fv`).
gc::CanFrame with_version(gc::CanFrame f, std::uint8_t version, std::uint16_t fv = 0) {
  const gc::MessageInfo* m = gc::find_message(f.id);
  f.data[1] = static_cast<std::uint8_t>((version << 4) | (f.data[1] & 0x0Fu));
  f.data[0] = m->request ? gc::frame_crc(f, m->data_id, fv) : gc::frame_crc(f, m->data_id);
  return f;
}

class GateProcess : public ::testing::Test {
 protected:
  // Starts the emulator and the link (start() then waits until the gate reports OPEN).
  void start_no_wait(std::vector<std::string> extra = {}) {
    std::vector<std::string> argv = {GATELINK_EMULATOR};
#if GATELINK_TEST_CAN
    argv.insert(argv.end(), {"--bus", std::string("can:") + kCanIf});
#else
    auto t = UdpTransport::open(0, 9);
    ASSERT_TRUE(t.has_value());
    udp_ = t->get();
    transport_ = std::move(t).value();
    argv.insert(argv.end(), {"--bus", "udp:0:" + std::to_string(udp_->local_port())});
#endif
    argv.insert(argv.end(), {"--gate-clock-offset-us", std::to_string(clock_offset_us_)});
    argv.insert(argv.end(), extra.begin(), extra.end());
    ASSERT_TRUE(emu_.start(argv));
    const std::string ready = emu_.wait_line("READY ", kWait);
    ASSERT_FALSE(ready.empty()) << "the emulator did not start";
#if GATELINK_TEST_CAN
    TransportError err{};
    transport_ = open_transport(std::string("can:") + kCanIf, Side::Onboard, &err);
    ASSERT_TRUE(transport_) << to_string(err);
#else
    // "READY udp:127.0.0.1:LOCAL->PEER": the emulator's port is LOCAL.
    const auto colon = ready.rfind(':');
    const auto arrow = ready.find("->");
    ASSERT_NE(arrow, std::string::npos);
    gate_port_ = static_cast<std::uint16_t>(std::stoi(ready.substr(colon + 1, arrow - colon - 1)));
    udp_->set_peer_port(gate_port_);
#endif
    node_ = std::make_unique<LinkNode>(*transport_, link_);
    node_->on_tx = [this](const gc::CanFrame& f, micros_t) {
      sent_.push_back(f);
      if (f.id == static_cast<std::uint32_t>(gc::MsgId::OnboardHeartbeat)) last_heartbeat_ = f;
      if (f.id == static_cast<std::uint32_t>(gc::MsgId::ParamGet)) last_param_get_ = f;
      if (f.id == static_cast<std::uint32_t>(gc::MsgId::GateCommand)) last_command_ = f;
    };
    node_->on_rx = [this](const RxItem& item) {
      if (item.kind == RxItem::Kind::Frame &&
          item.frame.id == static_cast<std::uint32_t>(gc::MsgId::GateStatus)) {
        last_status_ = item.frame;
        last_status_rx_us_ = item.rx_time_us;
      }
      if (item.kind == RxItem::Kind::Frame &&
          item.frame.id == static_cast<std::uint32_t>(gc::MsgId::ParamAck)) {
        last_param_ack_ = item.frame;
      }
    };
  }
  void start(std::vector<std::string> extra = {}) {
    start_no_wait(std::move(extra));
    if (::testing::Test::HasFatalFailure()) return;
    ASSERT_TRUE(wait_state(gc::GateState::Open)) << "gate never OPEN";
  }

  bool wait_state(gc::GateState s, micros_t timeout = kWait) {
    return node_->run_until([&] { return link_.have_status() && link_.status().state == s; },
                            timeout);
  }

  // Waits for a gate event of this kind (events of other kinds are kept for later waits).
  bool wait_event(gc::Event ev, LinkEvent& out, micros_t timeout = kWait) {
    return node_->run_until(
        [&] {
          LinkEvent e;
          while (link_.pop_event(e)) events_.push_back(e);
          for (auto it = events_.begin(); it != events_.end(); ++it) {
            if (it->kind == LinkEvent::Kind::Gate && it->gate_event.event == ev) {
              out = *it;
              events_.erase(it);
              return true;
            }
          }
          return false;
        },
        timeout);
  }

  void read_all_params() {
    for (std::size_t i = 0; i < gc::kParamCount; ++i) {
      auto v = node_->get_param(static_cast<std::uint8_t>(i), kWait);
      ASSERT_TRUE(v.has_value()) << "param " << i << ": " << to_string(v.error());
    }
  }

  CommandResult command(gc::Command c, std::uint32_t arg) {
    auto r = node_->run_command(c, arg, kWait);
    EXPECT_TRUE(r.has_value()) << "no answer to command " << static_cast<int>(c);
    return r ? *r : CommandResult{};
  }

  // Puts a frame on the bus from outside the link: cansend on CAN; on UDP a datagram to the gate
  // (to_gate) or to the link.
  void inject(const gc::CanFrame& f, bool to_gate) {
#if GATELINK_TEST_CAN
    (void)to_gate;
    // The link keeps receiving while cansend runs: a process that stops reading for seconds
    // lets the socket's receive buffer overflow (about 2 s of gate traffic), and the kernel
    // drops the newest frames, the injected one among them.
    ChildProcess c;
    ASSERT_TRUE(c.start({"/bin/cansend", kCanIf, hex_frame(f)}));
    ASSERT_TRUE(node_->run_until([&] { return c.exited(); }, kWait));
    EXPECT_EQ(c.exit_status(), 0);
#else
    const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
    ASSERT_GE(s, 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(to_gate ? gate_port_ : udp_->local_port());
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    std::uint8_t buf[kUdpFrameBytes];
    udp_pack(f, buf);
    EXPECT_EQ(::sendto(s, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&to), sizeof to), 16);
    ::close(s);
#endif
  }

  std::uint32_t remote(gc::CounterIndex i) {
    std::uint32_t v = 0;
    return link_.remote_counter(i, v) ? v : 0;
  }
  // Waits until the gate's counter i reached at least `want`.
  bool wait_remote(gc::CounterIndex i, std::uint32_t want) {
    return node_->run_until([&] { return remote(i) >= want; }, kWait);
  }

  std::int64_t clock_offset_us_ = 0;
  ChildProcess emu_;
  std::unique_ptr<Transport> transport_;
  UdpTransport* udp_ = nullptr;
  std::uint16_t gate_port_ = 0;
  GateLink link_;
  std::unique_ptr<LinkNode> node_;
  std::vector<gc::CanFrame> sent_;
  std::vector<LinkEvent> events_;
  gc::CanFrame last_heartbeat_{};
  gc::CanFrame last_status_{};
  gc::CanFrame last_param_get_{};
  gc::CanFrame last_command_{};
  gc::CanFrame last_param_ack_{};
  micros_t last_status_rx_us_ = 0;
};

TEST_F(GateProcess, ArmContactCloseLatch) {
  start({"--latch-switch"});
  ASSERT_TRUE(
      node_->set_param(static_cast<std::uint8_t>(gc::ParamIndex::LatchSwitchFitted), 1, kWait)
          .has_value());
  read_all_params();
  // The set changed the gate's hash: the link forgot the one reported at boot until it asks again.
  EXPECT_FALSE(link_.config_hash_ok().has_value());
  EXPECT_EQ(command(gc::Command::RequestInfo, 0).state, CommandResult::State::Acked);
  node_->run_until([&] { return link_.config_hash_ok().has_value(); }, kWait);
  ASSERT_TRUE(link_.config_hash_ok().has_value())
      << "the gate never reported its configuration hash";
  EXPECT_TRUE(link_.config_hash_ok().value());

  // A wrong hash is refused; the right one arms.
  EXPECT_EQ(command(gc::Command::Arm, link_.expected_hash() ^ 1u).state,
            CommandResult::State::Rejected);
  EXPECT_EQ(link_.command_result().reason, gc::RejectReason::HashMismatch);
  ASSERT_EQ(command(gc::Command::Arm, link_.expected_hash()).state, CommandResult::State::Acked);
  ASSERT_TRUE(wait_state(gc::GateState::Armed));

  // Let the clock estimate settle, then press the bar into the gate (8 N > 3 N threshold).
  node_->spin_until(monotonic_now_us() + 300'000);
  const micros_t pressed_us = monotonic_now_us();
  ASSERT_TRUE(emu_.send_line("force 8.0"));
  LinkEvent contact, closed, latch;
  ASSERT_TRUE(wait_event(gc::Event::Contact, contact));
  ASSERT_TRUE(contact.has_local_time);
  // The contact, placed on our clock through the offset estimate, lies after the press was
  // requested and before its event arrived.
  EXPECT_GE(contact.local_time_us, pressed_us - 1000);
  EXPECT_LE(contact.local_time_us, contact.rx_time_us + 1000);
  ASSERT_TRUE(wait_event(gc::Event::Closed, closed));
  EXPECT_GT(closed.gate_event.value, 0u);  // contact-to-closed latency, us
  ASSERT_TRUE(wait_event(gc::Event::LatchConfirmed, latch));
  ASSERT_TRUE(wait_state(gc::GateState::Closed));
  std::printf("contact-to-closed latency reported by the gate: %u us\n", closed.gate_event.value);
}

TEST_F(GateProcess, ReleaseRefusedThenAccepted) {
  start();
  read_all_params();
  ASSERT_EQ(command(gc::Command::ManualClose, 0).state, CommandResult::State::Acked);
  ASSERT_TRUE(wait_state(gc::GateState::Closed));
  const std::uint32_t code = gc::release_code(link_.expected_hash());

  // In flight (Approach) a release is refused even with the right code.
  link_.set_phase(gc::MissionPhase::Approach);
  node_->spin_until(monotonic_now_us() + 250'000);
  auto r = command(gc::Command::Release, code);
  EXPECT_EQ(r.state, CommandResult::State::Rejected);
  EXPECT_EQ(r.reason, gc::RejectReason::PhaseForbids);
  // On the ground, a wrong confirmation code is refused.
  link_.set_phase(gc::MissionPhase::Ground);
  node_->spin_until(monotonic_now_us() + 250'000);
  r = command(gc::Command::Release, code ^ 0x10u);
  EXPECT_EQ(r.state, CommandResult::State::Rejected);
  EXPECT_EQ(r.reason, gc::RejectReason::BadConfirmation);
  EXPECT_EQ(link_.status().state, gc::GateState::Closed);
  // On the ground with the right code it opens.
  r = command(gc::Command::Release, code);
  EXPECT_EQ(r.state, CommandResult::State::Acked);
  LinkEvent released;
  EXPECT_TRUE(wait_event(gc::Event::Released, released));
  EXPECT_TRUE(wait_state(gc::GateState::Open));
}

// A command replayed byte for byte, soon and after 1.2 s more of silence on its ID (which used to
// re-synchronise the alive counter and let it act again): the gate refuses both by the freshness
// of requests (stale: outside the window; or, once more than 2.1 s old, as a slow cansend start
// in the VM can make it, bad CRC: its FV high byte differs), counts them and acts once only.
TEST_F(GateProcess, ReplayedCommandActsOnce) {
  start();
  ASSERT_TRUE(node_->run_until(
      [&] {
        std::uint32_t v;
        return link_.remote_counter(gc::CounterIndex::LoopOverruns, v);
      },
      kWait));
  ASSERT_EQ(command(gc::Command::Tare, 0).state, CommandResult::State::Acked);
  const gc::CanFrame replay = last_command_;
  ASSERT_NE(replay.dlc, 0);
  // Counters of the gate, once they include the accepted Tare; its answer is behind us.
  node_->spin_until(monotonic_now_us() + 900'000);
  for (LinkEvent old; link_.pop_event(old);) {
  }
  events_.clear();
  const auto refused = [&] {
    return remote(gc::CounterIndex::RxRepeatedCounter) + remote(gc::CounterIndex::RxStaleCounter) +
           remote(gc::CounterIndex::RxBadCrc);
  };
  const std::uint32_t refused0 = refused();
  inject(replay, true);
  node_->spin_until(monotonic_now_us() + 1'200'000);
  inject(replay, true);
  EXPECT_TRUE(node_->run_until([&] { return refused() >= refused0 + 2; }, kWait));
  LinkEvent e;
  while (link_.pop_event(e)) events_.push_back(e);
  int acks = 0;
  for (const auto& x : events_) {
    acks += x.kind == LinkEvent::Kind::Gate && x.gate_event.event == gc::Event::CommandAck &&
            x.gate_event.detail == static_cast<std::uint8_t>(gc::Command::Tare);
  }
  EXPECT_EQ(acks, 0) << "a replayed Tare was acted on";
}

TEST_F(GateProcess, MalformedFramesRejectedAndCountedOnBothSides) {
  start();
  // Baselines once a full round of the gate's counters has arrived.
  ASSERT_TRUE(node_->run_until(
      [&] {
        std::uint32_t v;
        return link_.remote_counter(gc::CounterIndex::LoopOverruns, v);
      },
      kWait));
  const auto onboard0 = link_.rx_counters();
  const std::uint32_t g_crc = remote(gc::CounterIndex::RxBadCrc),
                      g_dlc = remote(gc::CounterIndex::RxWrongDlc),
                      g_id = remote(gc::CounterIndex::RxUnknownId),
                      g_ver = remote(gc::CounterIndex::RxBadVersion),
                      g_rep = remote(gc::CounterIndex::RxRepeatedCounter) +
                              remote(gc::CounterIndex::RxStaleCounter);

  gc::Sender forger;
  gc::GateCommand cmd;
  cmd.command = gc::Command::Tare;
  gc::GateStatus st;
  st.state = gc::GateState::Open;
  // Request frames are stamped with the gate clock as the link knows it.
  ASSERT_TRUE(link_.gate_clock_known());
  const auto gate_now = [&] { return link_.gate_time_now(monotonic_now_us()); };
  // Bad CRC.
  gc::CanFrame f = forger.make(cmd, gate_now());
  f.data[0] ^= 0xFF;
  inject(f, true);
  f = forger.make(st);
  f.data[0] ^= 0xFF;
  inject(f, false);
  // Wrong DLC (one byte short).
  f = forger.make(cmd, gate_now());
  f.dlc = static_cast<std::uint8_t>(f.dlc - 1);
  inject(f, true);
  f = forger.make(st);
  f.dlc = static_cast<std::uint8_t>(f.dlc - 1);
  inject(f, false);
  // Unknown ID inside the gatecan block: both sides see it on CAN; on UDP send it to each.
  f = forger.make(st);
  f.id = 0x1F0;
  inject(f, true);
#if !GATELINK_TEST_CAN
  inject(f, false);
#else
  // Outside the gatecan block: the kernel filters drop it on both sides (never counted).
  f.id = 0x300;
  inject(f, true);
#endif
  // Unknown layout version with a valid CRC.
  f = forger.make(cmd, gate_now());
  inject(with_version(
             f, 0x7,
             gc::reconstruct_freshness(f.data[gc::kFreshnessByte], gc::freshness_at(gate_now()))),
         true);
  inject(with_version(forger.make(st), 0x7), false);
  // Replays: the last ParamGet we sent and the last ParamAck we received, again. On-demand
  // messages, so nothing newer of the same ID comes between (a replay of a 50 Hz frame delayed by
  // more than 10 periods would look like a fresh frame after lost ones: the 4-bit counter's
  // limit). Each replay follows its own request at once: a replay that comes after the ID was
  // quiet for kResyncAfter_us (1 s; one slow cansend start on a loaded TCG guest) is taken, by
  // design, for a restarted sender.
  ASSERT_TRUE(node_->get_param(0, kWait).has_value());
  ASSERT_NE(last_param_ack_.dlc, 0);
  inject(last_param_ack_, false);
  ASSERT_TRUE(node_->get_param(1, kWait).has_value());
  ASSERT_NE(last_param_get_.dlc, 0);
  inject(last_param_get_, true);

  // Onboard side.
  ASSERT_TRUE(node_->run_until(
      [&] {
        const auto& c = link_.rx_counters();
        return c.bad_crc > onboard0.bad_crc && c.wrong_dlc > onboard0.wrong_dlc &&
               c.unknown_id > onboard0.unknown_id && c.bad_version > onboard0.bad_version &&
               c.repeated_counter > onboard0.repeated_counter;
      },
      kWait))
      << "onboard counters now: bad_crc " << link_.rx_counters().bad_crc << " wrong_dlc "
      << link_.rx_counters().wrong_dlc << " unknown_id " << link_.rx_counters().unknown_id
      << " bad_version " << link_.rx_counters().bad_version << " repeated "
      << link_.rx_counters().repeated_counter << " stale " << link_.rx_counters().stale_counter;
  const auto& c = link_.rx_counters();
  EXPECT_EQ(c.bad_crc, onboard0.bad_crc + 1);
  EXPECT_EQ(c.wrong_dlc, onboard0.wrong_dlc + 1);
  EXPECT_EQ(c.unknown_id, onboard0.unknown_id + 1);
  EXPECT_EQ(c.bad_version, onboard0.bad_version + 1);
#if GATELINK_TEST_CAN
  // The O2G frames injected for the gate never reached the link's socket (kernel filter).
  EXPECT_EQ(link_.counters().other_direction, 0u);
#endif
  // Gate side, as the gate reports it in its GateCounters frames.
  EXPECT_TRUE(wait_remote(gc::CounterIndex::RxBadCrc, g_crc + 1));
  EXPECT_TRUE(wait_remote(gc::CounterIndex::RxWrongDlc, g_dlc + 1));
  EXPECT_TRUE(wait_remote(gc::CounterIndex::RxUnknownId, g_id + 1));
  EXPECT_TRUE(wait_remote(gc::CounterIndex::RxBadVersion, g_ver + 1));
  EXPECT_TRUE(node_->run_until(
      [&] {
        return remote(gc::CounterIndex::RxRepeatedCounter) +
                   remote(gc::CounterIndex::RxStaleCounter) >=
               g_rep + 1;
      },
      kWait));
  // None of it changed the gate's state.
  EXPECT_EQ(link_.status().state, gc::GateState::Open);
}

TEST_F(GateProcess, SilenceDetectedWithinHeartbeatTimeoutOnBothSides) {
  start();
  const micros_t timeout_us =
      static_cast<micros_t>(gc::default_params().get(gc::ParamIndex::HeartbeatTimeout_ms)) * 1000;
  // Gate side: our heartbeat stops; the gate reports the loss (and never moves the servo).
  link_.set_heartbeat_enabled(false);
  LinkEvent lost;
  ASSERT_TRUE(wait_event(gc::Event::HeartbeatLost, lost));
  link_.set_heartbeat_enabled(true);
  LinkEvent restored;
  EXPECT_TRUE(wait_event(gc::Event::HeartbeatRestored, restored));
  EXPECT_EQ(link_.status().state, gc::GateState::Open);

  // Onboard side: the gate falls silent (process stopped); the link notices within the timeout,
  // measured on the kernel receive times of the last frame.
  emu_.stop();
  const micros_t stopped_at = monotonic_now_us();
  ASSERT_TRUE(node_->run_until([&] { return link_.gate_silent(); }, 3 * timeout_us));
  const micros_t detected_at = monotonic_now_us();
  micros_t last_rx = last_status_rx_us_;
  LinkEvent e;
  micros_t silence_at = 0;
  while (link_.pop_event(e)) {
    if (e.kind == LinkEvent::Kind::SilenceStarted) silence_at = e.rx_time_us;
  }
  ASSERT_GT(silence_at, 0);
  std::printf("silence detected %.1f ms after the last status frame (timeout %.0f ms)\n",
              static_cast<double>(silence_at - last_rx) / 1000.0,
              static_cast<double>(timeout_us) / 1000.0);
  EXPECT_GE(silence_at - last_rx, timeout_us - 25'000);  // GateTime/Counters may follow the status
  EXPECT_LE(silence_at - last_rx,
            timeout_us + 300'000);  // scheduling slack on a loaded 2-core CI host
  EXPECT_LE(silence_at, detected_at);
  (void)stopped_at;
  emu_.resume();
  EXPECT_TRUE(node_->run_until([&] { return !link_.gate_silent(); }, kWait));
}

TEST_F(GateProcess, ClockOffsetWithin1msAcrossGateClockWrap) {
  // The gate's u32 clock = monotonic + offset, chosen so that it wraps about 1 s from now.
  const micros_t now = monotonic_now_us();
  clock_offset_us_ = (std::int64_t{1} << 32) - (now % (std::int64_t{1} << 32)) - kSecond;
  start();
  node_->spin_until(monotonic_now_us() + 2 * kSecond);
  ASSERT_GE(link_.clock().samples(), gc::ClockOffsetEstimator::kMinSamples);
  for (int i = 0; i < 5; ++i) {
    const micros_t local = monotonic_now_us();
    const auto gate_stamp = static_cast<std::uint32_t>(local + clock_offset_us_);
    auto mapped = link_.clock().to_local(gate_stamp);
    ASSERT_TRUE(mapped.has_value());
    const double err_us = static_cast<double>(*mapped - local);
    std::printf("clock offset error %.0f us (drift %.1f ppm)\n", err_us, link_.clock().drift_ppm());
    EXPECT_LT(std::abs(err_us), 1000.0);
    node_->spin_until(monotonic_now_us() + 100'000);
  }
}

TEST_F(GateProcess, ForceScriptFileDrivesContact) {
  // 0 N, then 9 N from 2.5 s after the emulator started: the gate must be armed by then.
  const std::string script = std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") +
                             "/airdock_force_" + std::to_string(::getpid()) + ".txt";
  {
    std::ofstream out(script);
    out << "# t_s force_N\n0.0 0.0\n2.5 9.0\n";
  }
  start({"--force-script", script});
  read_all_params();
  ASSERT_EQ(command(gc::Command::Arm, link_.expected_hash()).state, CommandResult::State::Acked);
  LinkEvent contact;
  ASSERT_TRUE(wait_event(gc::Event::Contact, contact));
  EXPECT_TRUE(wait_state(gc::GateState::Closed));
  std::remove(script.c_str());
}

TEST_F(GateProcess, BenchBuildTakesLoadCellSamplesFromTheBus) {
  // The bench build's load cell is the bus: BenchLoadCell frames at 80 Hz (HX711 rate), raw
  // counts as the gauge would read them (1e-5 N per count; 9 N = 900000 counts above zero).
  gc::Sender bench;
  std::uint16_t seq = 0;
  std::int32_t counts = 12'000;
  micros_t next = 0;
  auto stream_for = [&](micros_t dur_us) {
    const micros_t end = monotonic_now_us() + dur_us;
    while (monotonic_now_us() < end) {
      if (monotonic_now_us() >= next) {
        next = monotonic_now_us() + 12'500;
        node_->send_raw(bench.make(gc::BenchLoadCell{counts + (seq % 3), seq}));
        ++seq;
      }
      node_->spin_until(std::min(end, next));
    }
  };
  // The gate reaches OPEN only once samples flow (SELF_TEST counts them): do not wait for it.
  start_no_wait({"--bench"});
  ASSERT_FALSE(HasFatalFailure());
  stream_for(1'000'000);
  // If the samples started later than the gate's self-test window (a slow start under load),
  // SELF_TEST faulted the load cell as too slow; the bench procedure is then ClearFault.
  for (int i = 0; i < 3 && link_.have_status() && link_.status().state == gc::GateState::Fault;
       ++i) {
    link_.command(gc::Command::ClearFault, 0, monotonic_now_us());
    stream_for(1'000'000);
  }
  ASSERT_TRUE(link_.have_status());
  ASSERT_EQ(link_.status().state, gc::GateState::Open);
  EXPECT_NE(link_.status().flags & (1u << static_cast<unsigned>(gc::StatusFlag::BenchBuild)), 0u);
  link_.arm(monotonic_now_us());
  stream_for(1'300'000);
  ASSERT_EQ(link_.command_result().state, CommandResult::State::Acked);
  counts += 900'000;
  stream_for(1'000'000);
  LinkEvent contact;
  EXPECT_TRUE(wait_event(gc::Event::Contact, contact, 0));
  EXPECT_EQ(link_.status().state, gc::GateState::Closed);
}

#if GATELINK_TEST_CAN
TEST_F(GateProcess, CandumpCaptureDecodesToWhatWasSent) {
  const std::string cap = "/tmp/candump.log";
  ChildProcess dump;
  ASSERT_TRUE(dump.start({"/bin/candump", "-L", kCanIf}, cap));
  ::usleep(200'000);  // candump binds its socket
  start();
  read_all_params();
  ASSERT_EQ(command(gc::Command::Tare, 0).state, CommandResult::State::Acked);
  node_->spin_until(monotonic_now_us() + 300'000);
  ::usleep(100'000);
  dump.terminate();

  std::ifstream in(cap);
  std::string line;
  std::vector<gc::CanFrame> captured;
  std::size_t undecodable = 0;
  gc::Freshness fresh{};  // request frames: checked against the last GateTime in the capture
  while (std::getline(in, line)) {
    // "(1700000000.123456) vcan0 0D0#A1B2..."
    const auto sp = line.rfind(' ');
    gc::CanFrame f;
    ASSERT_TRUE(gc::parse_candump(line.substr(sp + 1).c_str(), f)) << line;
    char text[160];
    if (gc::to_text(f, text, sizeof text, fresh) == 0) ++undecodable;
    if (auto t = gc::decode<gc::GateTime>(f)) fresh = gc::Freshness::at(t->gate_time_us);
    captured.push_back(f);
  }
  EXPECT_EQ(undecodable, 0u) << "every frame on the bus passes common's checks";
  // Every frame the link sent is in the capture, in order, byte for byte.
  std::size_t j = 0;
  for (const auto& s : sent_) {
    while (j < captured.size() && !(captured[j].id == s.id && captured[j].dlc == s.dlc &&
                                    std::memcmp(captured[j].data, s.data, s.dlc) == 0)) {
      ++j;
    }
    ASSERT_LT(j, captured.size()) << "sent frame " << hex_frame(s) << " missing from the capture";
    ++j;
  }
  // And the gate's frames in it decode: at least one status and the tare's acknowledgement.
  bool ack = false, status = false;
  for (const auto& f : captured) {
    if (auto e = gc::decode<gc::GateEvent>(f); e && e->event == gc::Event::CommandAck) ack = true;
    if (gc::decode<gc::GateStatus>(f)) status = true;
  }
  EXPECT_TRUE(ack);
  EXPECT_TRUE(status);
  std::printf("candump captured %zu frames, %zu sent by the link\n", captured.size(), sent_.size());
}

TEST_F(GateProcess, BusOffErrorFrameReported) {
  start();
  // An error frame as a controller raises it on bus-off (CAN_ERR_FLAG | CAN_ERR_BUSOFF), written
  // by a raw socket; vcan delivers it to sockets whose error mask asks for it.
  const int s = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(s, 0);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex(kCanIf));
  ASSERT_EQ(::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  can_frame cf{};
  cf.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  cf.can_dlc = CAN_ERR_DLC;
  ASSERT_EQ(::write(s, &cf, sizeof cf), static_cast<ssize_t>(sizeof cf)) << std::strerror(errno);
  ::close(s);
  EXPECT_TRUE(node_->run_until([&] { return link_.counters().bus_off >= 1; }, 2 * kSecond));
  // The emulated gate saw it too: it recovers, reports the bus-off as a Fault event and counts it.
  LinkEvent fault;
  ASSERT_TRUE(wait_event(gc::Event::Fault, fault));
  EXPECT_EQ(fault.gate_event.detail, static_cast<std::uint8_t>(gc::FaultBit::CanBusOff));
  EXPECT_TRUE(wait_remote(gc::CounterIndex::BusOffEvents, 1));
  EXPECT_EQ(link_.status().state, gc::GateState::Open);
}
#endif

}  // namespace
}  // namespace airdock::gatelink
