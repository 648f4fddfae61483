// SPDX-License-Identifier: MIT
// dock_gate_emulator: the gate MCU as a standalone process on SocketCAN or UDP, so the bench can
// run it as its own process and a person can try the gate (with dock_gate) without hardware.
//
//   dock_gate_emulator [--bus can:vcan0 | udp[:BASE] | udp:LOCAL:PEER] [--force-script FILE]
//                      [--stepped] [--bench] [--latch-switch] [--servo-feedback]
//                      [--gate-clock-offset-us N] [--loadcell hx711-80|hx711-10|adc-1k]
//                      [--noise-n N] [--vibration-n N]
//
// The gate inside is the firmware's GateHost (GateNode + logic on the host HAL), see emulator.hpp.
// Load-cell input: a force script (emulator/force_script.hpp, times from start), lines on stdin
// ("force 8.5" newtons, "counts 123456" raw), or BenchLoadCell frames over the bus (--bench).
// Time: real time (CLOCK_MONOTONIC, a 1 kHz loop), or --stepped: simulated time that advances
// only on stdin "step <us>" (1 ms logic steps, frames taken as they arrive), for deterministic
// runs driven by a bench. stdin "quit" ends it. stdout: "READY <transport>" once the bus is open,
// then one "EVENT ..." line per GateEvent sent. Exit: 0, 1 when the bus cannot be opened, 2 usage.
#include <poll.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "airdock/program_cli11.hpp"
#include "emulator/emulator.hpp"
#include "emulator/force_script.hpp"
#include "gatelink/transport.hpp"

namespace gc = airdock::gatecan;
using airdock::micros_t;
using namespace airdock::emulator;
using airdock::gatelink::monotonic_now_us;
using airdock::gatelink::RxItem;
using airdock::gatelink::Transport;

namespace {

struct Runner {
  Emulator* emu = nullptr;
  Transport* bus = nullptr;
  std::vector<gc::CanFrame> out;
  std::string stdin_buf;
  bool quit = false;
  micros_t step_request_us = 0;
  std::uint32_t tx_failed = 0;
  micros_t bus_off_until_us = 0;
  static constexpr micros_t kBusOffRecovery_us = 10'000;

  void handle_line(const std::string& line) {
    double v = 0;
    long long n = 0;
    if (std::sscanf(line.c_str(), "force %lf", &v) == 1) {
      emu->set_force_n(v);
    } else if (std::sscanf(line.c_str(), "counts %lld", &n) == 1) {
      emu->feed_counts(static_cast<std::int32_t>(n));
    } else if (std::sscanf(line.c_str(), "step %lld", &n) == 1 && n > 0) {
      step_request_us += n;
    } else if (line == "quit") {
      quit = true;
    } else if (!line.empty()) {
      std::fprintf(stderr, "dock_gate_emulator: unknown stdin command '%s'\n", line.c_str());
    }
  }

  // Reads whatever stdin has; wait_ms < 0 blocks. EOF ends a stepped run (nothing can drive its
  // time any more) but not a real-time one (started with stdin closed, e.g. from a script).
  void read_stdin(int wait_ms) {
    pollfd p{0, POLLIN, 0};
    if (::poll(&p, 1, wait_ms) <= 0) return;
    char buf[512];
    const ssize_t k = ::read(0, buf, sizeof buf);
    if (k <= 0) {
      if (wait_ms != 0) quit = true;
      stdin_open = false;
      return;
    }
    stdin_buf.append(buf, static_cast<std::size_t>(k));
    for (std::size_t nl; (nl = stdin_buf.find('\n')) != std::string::npos;) {
      handle_line(stdin_buf.substr(0, nl));
      stdin_buf.erase(0, nl + 1);
    }
  }
  bool stdin_open = true;

  void receive_all(micros_t local_now_us) {
    for (;;) {
      auto item = bus->receive(0);
      if (!item) return;
      switch (item->kind) {
        case RxItem::Kind::Frame:
          emu->on_frame(item->frame);
          break;
        case RxItem::Kind::BusOff:
          // The bxCAN recovers by itself (automatic bus-off management: 128 x 11 recessive bits,
          // 1.4 ms at 1 Mbit/s); the emulated controller stays off for kBusOffRecovery_us.
          emu->set_bus_off(true);
          bus_off_until_us = local_now_us + kBusOffRecovery_us;
          break;
        case RxItem::Kind::Restarted:
          emu->set_bus_off(false);
          bus_off_until_us = 0;
          break;
        case RxItem::Kind::BusError:
          break;  // the node sees error counters through the HAL only
      }
    }
  }

  void advance(micros_t local_us) {
    if (bus_off_until_us != 0 && local_us >= bus_off_until_us) {
      emu->set_bus_off(false);
      bus_off_until_us = 0;
    }
    out.clear();
    emu->advance_to(local_us, out);
    for (const auto& f : out) {
      if (!bus->send(f)) ++tx_failed;
      if (f.id == static_cast<std::uint32_t>(gc::MsgId::GateEvent)) {
        char text[160];
        if (gc::to_text(f, text, sizeof text) > 0) std::printf("EVENT %s\n", text);
      }
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "dock_gate_emulator: the airdock gate (firmware GateHost) as a process on SocketCAN or UDP"};
  airdock::program::add_version(app, "dock_gate_emulator");
  std::string bus_spec = "udp";
  std::string script_path;
  std::string loadcell = "hx711-80";
  bool stepped = false;
  EmulatorOptions eo;
  auto& ho = eo.host;
  ho.hal.loadcell.noise_n = 0.01f;  // a real HX711 is never perfectly still (and stuck is a fault)
  app.add_option("--bus", bus_spec, "can:IFACE, udp, udp:BASE or udp:LOCAL:PEER")
      ->capture_default_str();
  app.add_option("--force-script", script_path, "file of 't_s force_N' samples");
  app.add_flag("--stepped", stepped, "simulated time, advanced by stdin 'step <us>'");
  app.add_flag("--bench", ho.bench_build,
               "bench build: load-cell samples from BenchLoadCell frames");
  app.add_flag("--latch-switch", ho.hal.latch_switch, "a latch limit switch is wired");
  app.add_flag("--servo-feedback", ho.hal.servo_feedback, "a servo position tap is wired");
  app.add_option("--gate-clock-offset-us", eo.gate_clock_offset_us,
                 "gate u32 clock = local clock + this");
  app.add_option("--loadcell", loadcell, "hx711-80, hx711-10 or adc-1k")
      ->check(CLI::IsMember({"hx711-80", "hx711-10", "adc-1k"}))
      ->capture_default_str();
  app.add_option("--noise-n", ho.hal.loadcell.noise_n, "uniform load-cell noise, N")
      ->capture_default_str();
  app.add_option("--vibration-n", ho.hal.loadcell.vibration_n, "propeller vibration amplitude, N");
  AIRDOCK_CLI_PARSE(app, argc, argv);
  static const std::map<std::string, airdock::gate::host::LoadCellKind> kinds = {
      {"hx711-80", airdock::gate::host::LoadCellKind::kHx711_80Hz},
      {"hx711-10", airdock::gate::host::LoadCellKind::kHx711_10Hz},
      {"adc-1k", airdock::gate::host::LoadCellKind::kFastAdc1kHz}};
  ho.hal.loadcell.kind = kinds.at(loadcell);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);

  ForceScript script;
  if (!script_path.empty()) {
    std::size_t bad = 0;
    auto s = ForceScript::parse_file(script_path, &bad);
    if (!s) {
      std::fprintf(stderr, "dock_gate_emulator: %s: %s (line %zu)\n", script_path.c_str(),
                   s.error() == ScriptError::CannotOpen ? "cannot open" : "bad sample line", bad);
      return 2;
    }
    script = std::move(s).value();
    eo.script = &script;
  }
  airdock::gatelink::TransportError err{};
  auto bus = airdock::gatelink::open_transport(bus_spec, airdock::gatelink::Side::Gate, &err);
  if (!bus) {
    std::fprintf(stderr, "dock_gate_emulator: cannot open %s: %s\n", bus_spec.c_str(),
                 airdock::gatelink::to_string(err));
    return 1;
  }

  const micros_t local0 = stepped ? 0 : monotonic_now_us();
  ho.start_us = gate_start_us(local0, eo.gate_clock_offset_us);
  Emulator emu(eo);
  Runner r;
  r.emu = &emu;
  r.bus = bus.get();
  std::printf("READY %s\n", bus->name().c_str());

  if (stepped) {
    micros_t sim = local0;
    while (!r.quit) {
      r.read_stdin(-1);
      while (r.step_request_us >= 1000) {
        r.step_request_us -= 1000;
        sim += 1000;
        r.receive_all(sim);
        r.advance(sim);
      }
      std::printf("AT %lld\n", static_cast<long long>(sim));
    }
    return 0;
  }

  while (!r.quit) {
    if (r.stdin_open) r.read_stdin(0);
    const micros_t now = monotonic_now_us();
    r.receive_all(now);
    // After a stop (SIGSTOP) the loop catches up iteration by iteration, as a gate whose
    // clock kept running; its frames then leave in a burst.
    r.advance(now);
    // Wait until the next 1 ms tick, waking early for frames or stdin.
    const micros_t next = emu.host().now_us() - eo.gate_clock_offset_us;
    const micros_t wait = next - monotonic_now_us();
    if (wait > 0) {
      pollfd p[2] = {{bus->fd(), POLLIN, 0}, {r.stdin_open ? 0 : -1, POLLIN, 0}};
      ::poll(p, 2, static_cast<int>((wait + 999) / 1000));
    }
  }
  return 0;
}
