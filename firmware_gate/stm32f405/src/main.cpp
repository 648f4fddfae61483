// SPDX-License-Identifier: MIT
// The gate firmware's entry: board bring-up, then the 1 kHz control loop (GateNode::iterate)
// paced by the TIM2 microsecond clock. Everything is statically allocated. Built twice:
// gate_flight (refuses injected load-cell frames) and gate_bench (AIRDOCK_GATE_BENCH=1: takes
// its load-cell samples from BenchLoadCell frames, for HIL with the simulated world).
#include "board_hal.hpp"
#include "gate/node.hpp"

#ifndef AIRDOCK_GATE_BENCH
#define AIRDOCK_GATE_BENCH 0
#endif
#ifndef AIRDOCK_BUILD_ID
#define AIRDOCK_BUILD_ID 0
#endif

namespace gc = airdock::gatecan;
using airdock::gate::GateNode;
using airdock::gate::NodeOptions;
using airdock::gate::stm32::BoardHal;

namespace {
BoardHal g_board;
}  // namespace

// A fault (HardFault, stray IRQ) stops the loop but not TIM3: the servo keeps its last pulse in
// hardware until the IWDG resets the chip, and the backup latch resumes CLOSED at boot.
extern "C" void airdock_fault_handler() {
  for (;;) {
    asm volatile("nop");
  }
}

extern "C" int airdock_main() {
  gc::ParamValues p = gc::default_params();
  gc::ParamValues stored{};
  if (g_board.params_load(stored) && gc::params_valid(stored)) p = stored;
  const std::int32_t rate = p.get(gc::ParamIndex::ServoRate_Hz);
  g_board.init(static_cast<std::uint16_t>((1'000'000 + rate / 2) / rate),
               p.get(gc::ParamIndex::LoadCellKind) == 1,
               p.get(gc::ParamIndex::LatchSwitchFitted) != 0,
               p.get(gc::ParamIndex::ServoFeedbackFitted) != 0);
  NodeOptions opt;
  opt.bench_build = AIRDOCK_GATE_BENCH != 0;
  opt.build_id = AIRDOCK_BUILD_ID;
  opt.reset_cause = g_board.reset_cause();
  opt.boot_count = g_board.boot_count();
  opt.sysclk_hz = g_board.clocks().sysclk_hz;
  opt.clock_fallback = g_board.clocks().source == airdock::gate::stm32::ClockSource::kHsiFallback;
  static GateNode node(g_board, opt);
  node.iterate();  // first iteration at once: a latched gate gets its closed pulse now
  g_board.start_watchdog();
  std::uint32_t next = g_board.now_us32();
  for (;;) {
    next += GateNode::kLoopPeriodUs;
    // Wrap-safe wait for the next 1 ms tick; an overrun (next already past) runs at once.
    while (static_cast<std::int32_t>(g_board.now_us32() - next) < 0) {
    }
    node.iterate();
  }
}
