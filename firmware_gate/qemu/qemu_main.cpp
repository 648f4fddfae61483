// SPDX-License-Identifier: MIT
// The gate-logic test vectors on the Cortex-M4 (QEMU netduinoplus2, semihosting).
//   (no argument)  run every vector; exit status = number of failed vectors (ctest: gate-qemu)
//   count          also count the instructions of every gate::step and of every
//                  GateNode::iterate (node scenario) and print the worst of each
// Instruction counting: with `-icount shift=0` QEMU advances its virtual clock by exactly 1 ns per
// instruction, and its STM32F2xx timer model counts that clock at 1 GHz, so TIM2->CNT with
// PSC = 0 counts executed instructions (not cycles: QEMU models no pipeline or wait states).
// The image checks this itself: a block of exactly 64 NOPs must read 64 more than an empty block.
// The stack is painted at boot and its high-water mark is reported.
#include <cstdint>

#include "node_scenario.hpp"
#include "semihost.hpp"
#include "vectors/logic_vectors.hpp"

extern "C" std::uint32_t _sstack, _estack;

namespace {

namespace sh = airdock::gate::semihost;
using airdock::gate::vectors::kNumVectors;
using airdock::gate::vectors::kVectors;
using airdock::gate::vectors::VectorCtx;

volatile std::uint32_t& reg(std::uint32_t addr) {
  return *reinterpret_cast<volatile std::uint32_t*>(addr);
}
constexpr std::uint32_t kRccApb1Enr = 0x40023840u;
constexpr std::uint32_t kTim2 = 0x40000000u;
constexpr std::uint32_t kTimCr1 = kTim2 + 0x00, kTimEgr = kTim2 + 0x14, kTimCnt = kTim2 + 0x24,
                        kTimPsc = kTim2 + 0x28, kTimArr = kTim2 + 0x2C;

void counter_start() {
  reg(kRccApb1Enr) |= 1u;  // TIM2EN (QEMU ignores it; real hardware needs it)
  reg(kTimPsc) = 0;
  reg(kTimArr) = 0xFFFFFFFFu;
  reg(kTimEgr) = 1u;  // UG: load PSC
  reg(kTimCr1) = 1u;  // CEN
}
inline std::uint32_t counter() {
  return reg(kTimCnt);
}

std::uint32_t g_t0 = 0;
std::uint32_t g_worst = 0;
std::uint32_t g_worst_step = 0;
std::uint32_t g_step = 0;
std::uint32_t g_overhead = 0;

void before_step() {
  g_t0 = counter();
}
void after_step() {
  const std::uint32_t d = counter() - g_t0 - g_overhead;
  if (d > g_worst) {
    g_worst = d;
    g_worst_step = g_step;
  }
  ++g_step;
}

__attribute__((noinline)) std::uint32_t measure_nops(bool with_nops) {
  const std::uint32_t t0 = counter();
  if (with_nops) {
    asm volatile(".rept 64\n nop\n .endr" ::: "memory");
  }
  return counter() - t0;
}

void paint_stack() {
  // Paint below the current frame (the live frame sits near _estack).
  std::uint32_t* sp;
  asm volatile("mov %0, sp" : "=r"(sp));
  for (std::uint32_t* p = &_sstack; p < sp - 16; ++p) *p = 0xDEADBEEFu;
}
std::uint32_t stack_used() {
  const std::uint32_t* p = &_sstack;
  while (p < &_estack && *p == 0xDEADBEEFu) ++p;
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&_estack) -
                                    reinterpret_cast<std::uintptr_t>(p));
}

bool starts_with(const char* s, const char* prefix) {
  while (*prefix != '\0') {
    if (*s++ != *prefix++) return false;
  }
  return true;
}

}  // namespace

extern "C" int airdock_main() {
  paint_stack();
  char args[64] = {};
  const bool have_args = sh::cmdline(args, sizeof args);
  // The command line starts with the image name; look for the word "count" anywhere.
  bool count = false;
  if (have_args) {
    for (const char* p = args; *p != '\0'; ++p) {
      if (starts_with(p, "count")) count = true;
    }
  }
  if (count) {
    counter_start();
    const std::uint32_t empty = measure_nops(false);
    const std::uint32_t nops = measure_nops(true);
    sh::write("icount calibration: empty block ");
    sh::write_u32(empty);
    sh::write(", 64 NOPs ");
    sh::write_u32(nops);
    sh::write("\n");
    if (nops - empty != 64) {
      sh::write("FAIL: TIM2 does not count instructions (run qemu with -icount shift=0)\n");
      sh::exit(100);
    }
    // Cost of the two counter reads around an empty step.
    before_step();
    g_overhead = counter() - g_t0;
  }
  std::uint32_t failed = 0;
  std::uint32_t worst_all = 0;
  const char* worst_name = "";
  for (std::size_t i = 0; i < kNumVectors; ++i) {
    VectorCtx ctx;
    if (count) {
      ctx.before_step = before_step;
      ctx.after_step = after_step;
      g_worst = 0;
      g_step = 0;
    }
    kVectors[i].run(ctx);
    const bool ok = ctx.failed_expr == nullptr && ctx.checks > 0;
    sh::write(ok ? "PASS " : "FAIL ");
    sh::write(kVectors[i].name);
    sh::write(" checks=");
    sh::write_u32(ctx.checks);
    if (count) {
      sh::write(" steps=");
      sh::write_u32(g_step);
      sh::write(" worst_step_instructions=");
      sh::write_u32(g_worst);
      if (g_worst > worst_all) {
        worst_all = g_worst;
        worst_name = kVectors[i].name;
      }
    }
    if (!ok) {
      sh::write(" line=");
      sh::write_i32(ctx.failed_line);
      sh::write(" ");
      sh::write(ctx.failed_expr != nullptr ? ctx.failed_expr : "no checks");
      ++failed;
    }
    sh::write("\n");
  }
  // The whole control-loop iteration: GateNode::iterate over an in-RAM HAL.
  g_worst = 0;
  g_step = 0;
  const std::uint32_t vectors_stack = stack_used();
  paint_stack();
  const auto node = airdock::gate::qemu::run_node_scenario(count ? before_step : nullptr,
                                                           count ? after_step : nullptr);
  const std::uint32_t node_stack = stack_used();
  sh::write(node.passed ? "PASS node_scenario iterations=" : "FAIL node_scenario iterations=");
  sh::write_u32(node.iterations);
  if (!node.passed) {
    sh::write(" ");
    sh::write(node.failure);
    ++failed;
  }
  sh::write("\n");
  if (count) {
    sh::write("WORST GateNode::iterate instructions=");
    sh::write_u32(g_worst);
    sh::write(" at iteration ");
    sh::write_u32(g_worst_step);
    sh::write("\n");
    sh::write("WORST gate::step instructions=");
    sh::write_u32(worst_all);
    sh::write(" in ");
    sh::write(worst_name);
    sh::write("\n");
  }
  sh::write("stack high-water mark bytes: logic vectors=");
  sh::write_u32(vectors_stack);
  sh::write(" node scenario (GateNode::iterate path)=");
  sh::write_u32(node_stack);
  sh::write("\nvectors=");
  sh::write_u32(static_cast<std::uint32_t>(kNumVectors));
  sh::write(" failed=");
  sh::write_u32(failed);
  sh::write("\n");
  sh::exit(failed);
}
