// SPDX-License-Identifier: MIT
// Contact-to-closed latency (DESIGN §5 timing budget), measured on the host from a force step on
// the gauge to the modelled servo reaching its closed angle, for the two reference front ends:
//   A: HX711 at 80 Hz + 50 Hz analog servo      (paper: 0.2 s)
//   B: fast ADC at 1 kHz + 333 Hz digital servo  (target <= 0.1 s)
// Budget (worst case): (debounce + 1) sample periods (first sample containing the step, the
// median's one-sample delay, debounce - 1 more) + one 1 kHz loop period + one PWM period (the
// new pulse starts with the next period) + servo dead time + travel (60 deg at 0.08 s/60 deg).
// The step is applied at 16 phases across a sample period; worst and mean are printed.
// Terminal rise (heartbeats with HeartbeatFlag::TerminalRise): the terminal path (0.75-1.5 N) needs
// one sample less (terminal debounce 1), and it also closes on a light 1.5 N step the normal path
// ignores.
// HX711 settling: the HX711's digital filter settles a step in four conversion periods
// (datasheet: 50 ms at 80 Hz). Its model is the world's gauge (hil_tests/world hx711.hpp, the one
// the bench flies): where the world is built (AIRDOCK_WORLD_HX711, linked by
// hil_tests/world/CMakeLists.txt: the test, never the gate's HAL, uses it) the HX711 rows are
// also measured with the force stepped through it every 1 ms loop; the budget then grows by those
// four periods (an upper bound: the threshold is crossed before the output has fully settled).
#include <gtest/gtest.h>

#include <cstdio>
#include <optional>

#include "gate/gate_host.hpp"
#include "gatecan/gatecan.hpp"
#ifdef AIRDOCK_WORLD_HX711
#include "airdock/world/hx711.hpp"
#endif

namespace airdock::gate::host {
namespace {

namespace gc = airdock::gatecan;

struct Case {
  const char* name;
  LoadCellKind kind;
  std::uint16_t servo_hz;
  std::int32_t debounce;
  bool terminal = false;  // heartbeats carry HeartbeatFlag::TerminalRise
  float step_n = 8.0f;
  bool settling = false;  // HX711 output settling modelled
};

struct Result {
  double budget_ms;
  double worst_ms;
  double mean_ms;
  double firmware_part_us;  // detection-to-pulse inside the firmware
};

Result measure(const Case& c) {
  const bool fast = c.kind == LoadCellKind::kFastAdc1kHz;
  GateHostOptions o;
  o.hal.loadcell.kind = c.kind;
  o.hal.loadcell.counts_per_newton = fast ? 100.0f : 1.0e5f;  // 12-bit ADC: ~40 N full scale
  o.hal.loadcell.zero_counts = fast ? 2048 : 12'000;
  o.hal.loadcell.noise_n = fast ? 0.012f : 0.002f;
  o.hal.servo.period_us = static_cast<std::uint16_t>((1'000'000 + c.servo_hz / 2) / c.servo_hz);
  o.hal.servo.dead_time_us = 2'000;
  o.hal.servo.s_per_60deg = 0.08f;
  Result r{};
  const micros_t period = fast ? 1'000 : 12'500;
  const std::int32_t samples = c.terminal ? 1 + 1 : c.debounce + 1;
  const micros_t settling_us = c.settling ? 4 * period : 0;
  r.budget_ms = (samples * period + settling_us + 1'000 + o.hal.servo.period_us +
                 o.hal.servo.dead_time_us + 80'000) /
                1000.0;
  double sum = 0.0;
  const int phases = 16;
  for (int ph = 0; ph < phases; ++ph) {
    GateHost g(o);
    // The gauge's force as the converter's output reads it: through the HX711 filter, stepped
    // once per 1 ms loop from power-up, or at once.
    float force_n = 0.0f;
#ifdef AIRDOCK_WORLD_HX711
    std::optional<world::Hx711Settling> hx;
    if (c.settling) hx.emplace(1e6 / static_cast<double>(period), 1e-6 * o.loop_period_us);
#endif
    auto feed_force = [&] {
#ifdef AIRDOCK_WORLD_HX711
      if (hx) {
        g.set_force_n(static_cast<float>(hx->step(force_n)));
        return;
      }
#endif
      g.set_force_n(force_n);
    };
    gc::Sender tx;
    auto step = [&] {
      feed_force();
      g.step();
    };
    auto set = [&](gc::ParamIndex i, std::int32_t v) {
      g.push_rx(tx.make(gc::ParamSet{static_cast<std::uint8_t>(i), 0, v}, g.now_us32()));
      step();
    };
    for (const micros_t t0 = g.now_us(); g.now_us() - t0 < 300'000;) step();
    if (fast) {
      set(gc::ParamIndex::LoadCellKind, 1);
      set(gc::ParamIndex::CalScale_nN_per_count, 10'000'000);  // 1/100 N per count
      set(gc::ParamIndex::CalOffset_counts, 2048);
    }
    set(gc::ParamIndex::ServoRate_Hz, c.servo_hz);
    set(gc::ParamIndex::DebounceSamples, c.debounce);
    for (const micros_t t0 = g.now_us(); g.now_us() - t0 < 100'000;) step();
    g.push_rx(
        tx.make(gc::GateCommand{gc::Command::Arm, 0, g.node().config().config_hash}, g.now_us32()));
    const std::uint8_t flags =
        c.terminal ? static_cast<std::uint8_t>(
                         1u << static_cast<unsigned>(gc::HeartbeatFlag::TerminalRise))
                   : std::uint8_t{0};
    int since_hb = 0;
    auto step_with_heartbeat = [&] {
      if (since_hb++ % 100 == 0) {  // 10 Hz, as gatelink sends it
        g.push_rx(tx.make(gc::OnboardHeartbeat{gc::MissionPhase::Approach, flags, 0}));
      }
      step();
    };
    const micros_t t_armed = g.now_us();
    while (g.now_us() - t_armed < 200'000 + (ph * period) / phases) step_with_heartbeat();
    EXPECT_EQ(g.node().state().state, State::kArmed) << c.name;
    EXPECT_EQ(g.node().state().terminal, c.terminal) << c.name;
    const micros_t t_step = g.now_us();
    force_n = c.step_n;
    micros_t t_detect = 0;
    while (g.servo_angle_deg() < g.hal().servo.options().travel_deg - 0.5f &&
           g.now_us() - t_step < 1'000'000) {
      step_with_heartbeat();
      if (t_detect == 0 && g.node().state().state == State::kClosing) {
        t_detect = g.now_us();
        // The pulse was applied in the detecting iteration (before the clock advanced).
        r.firmware_part_us = g.hal().servo.pulse_us() == 2000 ? 0.0 : 1e9;
      }
    }
    const double ms = static_cast<double>(g.now_us() - t_step) / 1000.0;
    sum += ms;
    if (ms > r.worst_ms) r.worst_ms = ms;
  }
  r.mean_ms = sum / phases;
  return r;
}

TEST(Latency, ContactToClosedBudget) {
  const Case cases[] = {
      {"HX711 80 Hz + 50 Hz servo", LoadCellKind::kHx711_80Hz, 50, 2},
      {"fast ADC 1 kHz + 333 Hz servo", LoadCellKind::kFastAdc1kHz, 333, 3},
      {"HX711 + 50 Hz, terminal rise", LoadCellKind::kHx711_80Hz, 50, 2, true},
      {"fast ADC + 333 Hz, terminal rise", LoadCellKind::kFastAdc1kHz, 333, 3, true},
      {"HX711 + 50 Hz, terminal, 1.5 N", LoadCellKind::kHx711_80Hz, 50, 2, true, 1.5f},
      {"fast ADC + 333 Hz, terminal, 1.5 N", LoadCellKind::kFastAdc1kHz, 333, 3, true, 1.5f},
#ifdef AIRDOCK_WORLD_HX711
      {"HX711 settling + 50 Hz servo", LoadCellKind::kHx711_80Hz, 50, 2, false, 8.0f, true},
      {"HX711 settling + 333 Hz servo", LoadCellKind::kHx711_80Hz, 333, 2, false, 8.0f, true},
      {"HX711 settling + 50 Hz, terminal", LoadCellKind::kHx711_80Hz, 50, 2, true, 8.0f, true},
      {"HX711 settling + 50 Hz, term., 1.5 N", LoadCellKind::kHx711_80Hz, 50, 2, true, 1.5f, true},
#endif
  };
  std::printf("contact-to-closed latency (force step -> servo at 60 deg, 16 step phases)\n");
  std::printf("%-36s %10s %10s %10s\n", "front end", "budget ms", "worst ms", "mean ms");
  for (const Case& c : cases) {
    const Result r = measure(c);
    std::printf("%-36s %10.1f %10.1f %10.1f\n", c.name, r.budget_ms, r.worst_ms, r.mean_ms);
    EXPECT_LE(r.worst_ms, r.budget_ms + 1.0) << c.name;  // +1 ms: loop quantisation
    EXPECT_EQ(r.firmware_part_us, 0.0) << c.name << ": pulse not set in the detecting iteration";
    EXPECT_LT(r.worst_ms, 200.0) << c.name << " is slower than the paper";
    if (c.kind == LoadCellKind::kFastAdc1kHz) {
      EXPECT_LE(r.worst_ms, 100.0);
    }
  }
}

}  // namespace
}  // namespace airdock::gate::host
