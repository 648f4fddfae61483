// SPDX-License-Identifier: MIT
// dock_gate: the gate's command-line tool for the bench and the field.
//   dock_gate [--bus can:can0 | udp[:BASE] | udp:LOCAL:PEER] [--timeout S] COMMAND
//   status            state, force, flags, faults, clock offset, info pages, both sides' counters
//   counters          only the counters (ours and the gate's)
//   get NAME|INDEX|all   read parameters;  set NAME|INDEX VALUE   write one (gate must be OPEN)
//   arm | disarm | tare | close | self-test | clear-fault
//   calibrate --mass-g G  calibrate with a known mass on the gauge (gate OPEN)
//   release [--yes]   release a closed gate: asks to type RELEASE, sends MissionPhase::Ground
//   monitor [--seconds S]   print every frame decoded (common's to_text), enumerations as words
//   inject ID#HEX     send one raw frame (cansend syntax; for the UDP transport)
//   --version         dock_gate's git describe (at configure time) and the protocol version
// It sends the onboard heartbeat while it runs (phase Preflight; Ground for release), so run it
// with the mission application stopped, or use --listen-only (status/counters/monitor only).
// Before arm and release it reads every parameter back, so the hash it quotes is the gate's
// current configuration. Exit status: 0 ok (and --help, --version), 1 the gate refused or did
// not answer, 2 usage (unknown command or option, missing or malformed argument).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "airdock/program_cli11.hpp"
#include "gatelink/link.hpp"
#include "gatelink/node.hpp"
#include "gatelink/transport.hpp"

namespace gc = airdock::gatecan;
using namespace airdock::gatelink;
using airdock::micros_t;

namespace {

// Enumeration words from common's tables (the DBC's VAL_ names); "?" for an undefined value.
const char* word(const gc::ValueTable& t, std::uint32_t v) {
  const char* n = gc::name_of(t, v);
  return n != nullptr ? n : "?";
}
const char* state_name(gc::GateState s) {
  return word(gc::kGateStateNames, static_cast<std::uint32_t>(s));
}

const char* reject_name(gc::RejectReason r) {
  switch (r) {
    case gc::RejectReason::WrongState:
      return "wrong state";
    case gc::RejectReason::HashMismatch:
      return "configuration hash mismatch";
    case gc::RejectReason::SensorFault:
      return "sensor fault or too few load-cell samples";
    case gc::RejectReason::BadConfirmation:
      return "bad confirmation code";
    case gc::RejectReason::PhaseForbids:
      return "no fresh Ground heartbeat";
    case gc::RejectReason::BadArgument:
      return "bad argument";
    case gc::RejectReason::NotBenchBuild:
      return "not a bench build";
    default:
      return "unknown reason";
  }
}

const char* counter_name(gc::CounterIndex i) {
  return word(gc::kCounterIndexNames, static_cast<std::uint32_t>(i));
}

// The words of a decoded frame's enumerations, e.g. " [ARMED]" or " [CommandReject Arm
// HashMismatch]"; empty for frames without any.
std::string words_of(const gc::CanFrame& f, gc::Freshness fresh) {
  std::string w;
  switch (static_cast<gc::MsgId>(f.id)) {
    case gc::MsgId::GateStatus:
      if (auto m = gc::decode<gc::GateStatus>(f)) w = state_name(m->state);
      break;
    case gc::MsgId::GateEvent:
      if (auto m = gc::decode<gc::GateEvent>(f)) {
        w = word(gc::kEventNames, static_cast<std::uint32_t>(m->event));
        if (m->event == gc::Event::CommandAck || m->event == gc::Event::CommandReject) {
          w += std::string(" ") +
               (m->detail == 0 ? "BenchLoadCell" : word(gc::kCommandNames, m->detail));
        }
        if (m->event == gc::Event::CommandReject) {
          w += std::string(" ") + word(gc::kRejectReasonNames, m->value);
        }
      }
      break;
    case gc::MsgId::GateCommand:
      if (auto m = gc::decode<gc::GateCommand>(f, fresh)) {
        w = word(gc::kCommandNames, static_cast<std::uint32_t>(m->command));
      }
      break;
    case gc::MsgId::OnboardHeartbeat:
      if (auto m = gc::decode<gc::OnboardHeartbeat>(f)) {
        w = word(gc::kMissionPhaseNames, static_cast<std::uint32_t>(m->phase));
      }
      break;
    case gc::MsgId::ParamAck:
      if (auto m = gc::decode<gc::ParamAck>(f)) {
        w = word(gc::kParamStatusNames, static_cast<std::uint32_t>(m->status));
      }
      break;
    case gc::MsgId::GateCounters:
      if (auto m = gc::decode<gc::GateCounters>(f)) w = counter_name(m->index);
      break;
    case gc::MsgId::GateInfo:
      if (auto m = gc::decode<gc::GateInfo>(f)) {
        w = word(gc::kInfoPageNames, static_cast<std::uint32_t>(m->page));
      }
      break;
    default:
      break;
  }
  return w.empty() ? w : " [" + w + "]";
}

bool parse_param(const std::string& s, std::uint8_t& index) {
  for (std::size_t i = 0; i < gc::kParamCount; ++i) {
    if (s == gc::param_table()[i].name) {
      index = static_cast<std::uint8_t>(i);
      return true;
    }
  }
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 0);
  if (end == s.c_str() || *end != '\0' || v < 0 || v >= static_cast<long>(gc::kParamCount))
    return false;
  index = static_cast<std::uint8_t>(v);
  return true;
}

struct Tool {
  std::unique_ptr<Transport> transport;
  GateLink link;
  std::unique_ptr<LinkNode> node;
  micros_t timeout_us = 1'000'000;
  bool listen_only = false;
};

// Waits for the gate's status and asks for its info pages.
// The gate follows the alive counters of each message ID (common's Receiver); a dock_gate started
// right after another one restarts them at 0, which the gate takes for a replay until that ID
// has been quiet for kResyncAfter_us. So the first request waits until that long after start
// (the heartbeats sent meanwhile re-synchronise the heartbeat ID the same way).
bool connect(Tool& t) {
  const micros_t start = monotonic_now_us();
  const bool ok = t.node->run_until([&] { return t.link.have_status(); }, t.timeout_us);
  if (ok && !t.listen_only) {
    t.node->spin_until(start + gc::kResyncAfter_us + 50'000);
    t.link.command(gc::Command::RequestInfo, 0, monotonic_now_us());
    t.node->run_until(
        [&] { return t.link.command_result().state != CommandResult::State::Pending; },
        t.timeout_us);
  }
  if (!ok)
    std::fprintf(stderr, "dock_gate: no status from the gate on %s within %.1f s\n",
                 t.transport->name().c_str(), static_cast<double>(t.timeout_us) * 1e-6);
  return ok;
}

bool read_all_params(Tool& t, bool print) {
  for (std::size_t i = 0; i < gc::kParamCount; ++i) {
    auto v = t.node->get_param(static_cast<std::uint8_t>(i), t.timeout_us);
    if (!v) {
      std::fprintf(stderr, "dock_gate: get %s: %s\n", gc::param_table()[i].name,
                   to_string(v.error()));
      return false;
    }
    if (print) std::printf("%-24s %d\n", gc::param_table()[i].name, *v);
  }
  return true;
}

void print_counters(Tool& t) {
  const auto& c = t.link.rx_counters();
  std::printf(
      "onboard rx: accepted=%u bad_crc=%u wrong_dlc=%u unknown_id=%u repeated=%u stale=%u "
      "bad_version=%u bad_payload=%u lost=%u\n",
      c.accepted, c.bad_crc, c.wrong_dlc, c.unknown_id, c.repeated_counter, c.stale_counter,
      c.bad_version, c.bad_payload, c.lost_frames);
  const auto& l = t.link.counters();
  std::printf(
      "onboard link: bus_errors=%u bus_off=%u tx_frames=%u tx_errors=%u param_resends=%u "
      "param_timeouts=%u silences=%u gate_reboots=%u\n",
      l.bus_errors, l.bus_off, l.tx_frames, t.node->tx_errors(), l.param_resends, l.param_timeouts,
      l.silences, l.gate_reboots);
  std::printf("gate:");
  for (unsigned i = 0; i < static_cast<unsigned>(gc::CounterIndex::Count); ++i) {
    std::uint32_t v = 0;
    if (t.link.remote_counter(static_cast<gc::CounterIndex>(i), v)) {
      std::printf(" %s=%u", counter_name(static_cast<gc::CounterIndex>(i)), v);
    } else {
      std::printf(" %s=?", counter_name(static_cast<gc::CounterIndex>(i)));
    }
  }
  std::printf("\n");
}

int run_command(Tool& t, gc::Command c, std::uint32_t arg, const char* what) {
  auto r = t.node->run_command(c, arg, t.timeout_us);
  if (!r) {
    std::fprintf(stderr, "dock_gate: %s: %s\n", what, to_string(r.error()));
    return 1;
  }
  if (r->state == CommandResult::State::Rejected) {
    std::printf("%s: REJECTED (%s)\n", what, reject_name(r->reason));
    return 1;
  }
  std::printf("%s: accepted\n", what);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dock_gate: status, parameters and commands of the airdock gate"};
  app.require_subcommand(1);
  char version[160];
  std::snprintf(version, sizeof version, "dock_gate %s (gatecan protocol %u.%u, layout %u)",
                airdock::kVersion, gc::kProtocolMajor, gc::kProtocolMinor, gc::kLayoutVersion);
  app.set_version_flag("--version", std::string(version));
  std::string bus = "can:can0";
  double timeout_s = 1.0;
  bool listen_only = false;
  app.add_option("--bus", bus, "can:IFACE, udp, udp:BASE or udp:LOCAL:PEER")->capture_default_str();
  app.add_option("--timeout", timeout_s, "seconds to wait for each answer")->capture_default_str();
  app.add_flag("--listen-only", listen_only,
               "send nothing (no heartbeat): status, counters, monitor");

  auto* status = app.add_subcommand("status", "state, force, flags, clock offset, info, counters");
  auto* counters = app.add_subcommand("counters", "rejected-frame and bus counters of both sides");
  std::string get_name;
  auto* get = app.add_subcommand("get", "read a parameter (name, index or all)");
  get->add_option("param", get_name)->required();
  std::string set_name;
  std::int32_t set_value = 0;
  auto* set = app.add_subcommand("set", "write a parameter (gate OPEN)");
  set->add_option("param", set_name)->required();
  set->add_option("value", set_value)->required();
  auto* arm = app.add_subcommand("arm", "arm (quotes the configuration hash, tares)");
  auto* disarm = app.add_subcommand("disarm", "disarm");
  auto* tare = app.add_subcommand("tare", "tare the strain gauge");
  auto* close = app.add_subcommand("close", "close the gate manually");
  auto* selftest = app.add_subcommand("self-test", "re-run the self test");
  auto* clearfault = app.add_subcommand("clear-fault", "leave FAULT through SELF_TEST");
  double mass_g = 0;
  auto* calibrate = app.add_subcommand("calibrate", "calibrate with a known mass on the gauge");
  calibrate->add_option("--mass-g", mass_g, "the known mass in grams")
      ->required()
      ->check(CLI::Range(0.001, 1e6));
  bool yes = false;
  auto* release = app.add_subcommand("release", "release a closed gate (asks for confirmation)");
  release->add_flag("--yes", yes, "do not ask (scripts); the confirmation code is still sent");
  double monitor_s = 5.0;
  auto* monitor = app.add_subcommand("monitor", "print every frame, decoded");
  monitor->add_option("--seconds", monitor_s)->capture_default_str();
  std::string inject_text;
  auto* inject = app.add_subcommand("inject", "send one raw frame, cansend syntax ID#HEX");
  inject->add_option("frame", inject_text)->required();
  AIRDOCK_CLI_PARSE(app, argc, argv);

  Tool t;
  t.timeout_us = static_cast<micros_t>(timeout_s * 1e6);
  t.listen_only = listen_only;
  LinkConfig cfg;
  cfg.send_heartbeat = !listen_only;
  t.link = GateLink(cfg);
  TransportError err{};
  const bool raw_side = monitor->parsed() || inject->parsed();
  t.transport = open_transport(bus, raw_side ? Side::Monitor : Side::Onboard, &err);
  if (!t.transport) {
    std::fprintf(stderr, "dock_gate: cannot open %s: %s\n", bus.c_str(), to_string(err));
    return 1;
  }
  t.node = std::make_unique<LinkNode>(*t.transport, t.link);
  const bool sends = !(status->parsed() || counters->parsed() || monitor->parsed());
  if (listen_only && sends) {
    std::fprintf(stderr, "dock_gate: --listen-only allows status, counters and monitor only\n");
    return 2;
  }

  if (inject->parsed()) {
    gc::CanFrame f;
    if (!gc::parse_candump(inject_text.c_str(), f)) {
      std::fprintf(stderr, "dock_gate: not a frame: %s (want e.g. 0C0#0102030405060708)\n",
                   inject_text.c_str());
      return 2;
    }
    return t.node->send_raw(f) ? 0 : 1;
  }
  if (monitor->parsed()) {
    // Request frames (GateCommand, ParamSet) are checked against the gate clock of the last
    // GateTime seen on the bus (docs/protocol.md, "Freshness").
    t.node->on_rx = [fresh = gc::Freshness{}, gate_us = std::uint32_t{0},
                     gate_rx = micros_t{0}](const RxItem& item) mutable {
      char text[160];
      char dump[40];
      gc::format_candump(item.frame, dump, sizeof dump);
      if (item.kind == RxItem::Kind::Frame && gate_rx != 0) {
        fresh = gc::Freshness::at(gate_us + static_cast<std::uint32_t>(item.rx_time_us - gate_rx));
      }
      if (item.kind != RxItem::Kind::Frame) {
        std::printf("%.6f bus report class=0x%x\n", static_cast<double>(item.rx_time_us) * 1e-6,
                    item.error_class);
      } else if (gc::to_text(item.frame, text, sizeof text, fresh) > 0) {
        std::printf("%.6f %s %s%s\n", static_cast<double>(item.rx_time_us) * 1e-6, dump, text,
                    words_of(item.frame, fresh).c_str());
        if (auto m = gc::decode<gc::GateTime>(item.frame)) {
          gate_us = m->gate_time_us;
          gate_rx = item.rx_time_us;
        }
      } else {
        const auto c = gc::check_frame(item.frame, fresh);
        std::printf("%.6f %s (rejected: %s)\n", static_cast<double>(item.rx_time_us) * 1e-6, dump,
                    c ? "field out of range" : gc::to_string(c.error()));
      }
      std::fflush(stdout);
    };
    t.node->spin_until(monotonic_now_us() + static_cast<micros_t>(monitor_s * 1e6));
    return 0;
  }

  if (!connect(t)) return 1;

  if (status->parsed() || counters->parsed()) {
    // One full round of GateCounters (16 indices at 20 Hz) and the info pages.
    t.node->spin_until(monotonic_now_us() + 900'000);
    if (status->parsed()) {
      const auto& s = t.link.status();
      std::printf("state=%s force_N=%.2f flags=0x%02x faults=0x%02x servo_deg=%.1f\n",
                  state_name(s.state), s.force_cN * 0.01, s.flags, s.faults, s.servo_halfdeg * 0.5);
      if (auto off = t.link.clock().offset_us()) {
        std::printf("clock offset_us=%" PRId64 " drift_ppm=%.1f samples=%d\n", *off,
                    t.link.clock().drift_ppm(), t.link.clock().samples());
      }
      std::uint32_t v = 0;
      std::uint8_t x = 0;
      if (t.link.info(gc::InfoPage::Version, v, x)) {
        std::printf("firmware=%u.%u.%u protocol=%u.%u\n", v >> 16, (v >> 8) & 0xFF, v & 0xFF,
                    x >> 4, x & 0xF);
      }
      if (t.link.info(gc::InfoPage::BuildId, v, x)) std::printf("build_id=%08x\n", v);
      if (t.link.info(gc::InfoPage::BootCount, v, x)) std::printf("boot_count=%u\n", v);
      if (t.link.info(gc::InfoPage::ResetCause, v, x)) std::printf("reset_cause=0x%x\n", v);
      if (t.link.info(gc::InfoPage::ConfigHash, v, x)) {
        std::printf("config_hash=%08x (defaults: %08x)\n", v,
                    gc::config_hash(gc::default_params()));
      }
    }
    print_counters(t);
    return 0;
  }
  if (get->parsed()) {
    if (get_name == "all") return read_all_params(t, true) ? 0 : 1;
    std::uint8_t idx = 0;
    if (!parse_param(get_name, idx)) {
      std::fprintf(stderr, "dock_gate: unknown parameter %s\n", get_name.c_str());
      return 2;
    }
    auto v = t.node->get_param(idx, t.timeout_us);
    if (!v) {
      std::fprintf(stderr, "dock_gate: get %s: %s\n", get_name.c_str(), to_string(v.error()));
      return 1;
    }
    std::printf("%s %d\n", gc::param_table()[idx].name, *v);
    return 0;
  }
  if (set->parsed()) {
    std::uint8_t idx = 0;
    if (!parse_param(set_name, idx)) {
      std::fprintf(stderr, "dock_gate: unknown parameter %s\n", set_name.c_str());
      return 2;
    }
    auto v = t.node->set_param(idx, set_value, t.timeout_us);
    if (!v) {
      const auto& p = t.link.param_result();
      std::fprintf(stderr, "dock_gate: set %s: %s (status %u, value in force %d)\n",
                   set_name.c_str(), to_string(v.error()), static_cast<unsigned>(p.status),
                   p.value);
      return 1;
    }
    std::printf("%s %d\n", gc::param_table()[idx].name, *v);
    return 0;
  }
  if (arm->parsed()) {
    if (!read_all_params(t, false)) return 1;
    return run_command(t, gc::Command::Arm, t.link.expected_hash(), "arm");
  }
  if (disarm->parsed()) return run_command(t, gc::Command::Disarm, 0, "disarm");
  if (tare->parsed()) return run_command(t, gc::Command::Tare, 0, "tare");
  if (close->parsed()) return run_command(t, gc::Command::ManualClose, 0, "close");
  if (selftest->parsed()) return run_command(t, gc::Command::SelfTest, 0, "self-test");
  if (clearfault->parsed()) return run_command(t, gc::Command::ClearFault, 0, "clear-fault");
  if (calibrate->parsed()) {
    // The protocol carries the mass in milligrams (messages.hpp, Command::Calibrate).
    const auto mg = static_cast<std::uint32_t>(mass_g * 1000.0 + 0.5);
    return run_command(t, gc::Command::Calibrate, mg, "calibrate");
  }
  if (release->parsed()) {
    if (t.link.status().state != gc::GateState::Closed) {
      std::printf("release: the gate is %s, not CLOSED; sending anyway lets the gate judge it\n",
                  state_name(t.link.status().state));
    }
    if (!yes) {
      std::printf(
          "Releasing opens the gate and drops whatever it holds.\nType RELEASE to confirm: ");
      std::fflush(stdout);
      std::string answer;
      if (!std::getline(std::cin, answer) || answer != "RELEASE") {
        std::printf("release: not confirmed, nothing sent\n");
        return 1;
      }
    }
    if (!read_all_params(t, false)) return 1;
    // The gate accepts a release only while a fresh heartbeat says the vehicle is on the ground.
    t.link.set_phase(gc::MissionPhase::Ground);
    t.node->spin_until(monotonic_now_us() + 250'000);
    return run_command(t, gc::Command::Release, gc::release_code(t.link.expected_hash()),
                       "release");
  }
  return 2;
}
