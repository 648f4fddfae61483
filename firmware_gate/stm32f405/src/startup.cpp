// SPDX-License-Identifier: MIT
// Reset handler and vector table of the STM32F405 (RM0090 §12.2 table 61: 16 core exceptions +
// 82 peripheral IRQs). Reset_Handler: FPU on (CPACR CP10/CP11, PM0214 §4.6.1; hard-float code
// may run before main), .ramfunc copied to SRAM (code that runs while the flash is busy,
// gate.ld), .data copied, .bss zeroed, C++ constructors, then airdock_main(). Any
// unexpected exception lands in airdock_fault_handler (weak; the flight image overrides it to hold
// the servo and wait for the watchdog), so a stray interrupt never runs off into random code.
#include <cstdint>

extern "C" {
extern std::uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack, _siramfunc, _sramfunc,
    _eramfunc;
extern void (*__preinit_array_start[])();
extern void (*__preinit_array_end[])();
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
// The image's entry (ISO C++ forbids calling main itself).
int airdock_main();
void Reset_Handler();
void airdock_fault_handler();
void SysTick_Handler() __attribute__((weak, alias("airdock_default_handler")));
void airdock_default_handler();
}

extern "C" __attribute__((weak)) void airdock_fault_handler() {
  for (;;) {
    __asm volatile("nop");  // the IWDG (if started) resets; the backup latch resumes CLOSED
  }
}

extern "C" void airdock_default_handler() {
  airdock_fault_handler();
}

extern "C" __attribute__((noreturn)) void Reset_Handler() {
  // CPACR (0xE000ED88): full access to CP10 and CP11.
  *reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u) |= (0xFu << 20);
  __asm volatile("dsb\n isb" ::: "memory");
  const std::uint32_t* code = &_siramfunc;
  for (std::uint32_t* dst = &_sramfunc; dst < &_eramfunc;) *dst++ = *code++;
  __asm volatile("dsb\n isb" ::: "memory");  // the copied code is fetched after this
  const std::uint32_t* src = &_sidata;
  for (std::uint32_t* dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (std::uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0;
  for (auto** f = __preinit_array_start; f < __preinit_array_end; ++f) (*f)();
  for (auto** f = __init_array_start; f < __init_array_end; ++f) (*f)();
  airdock_main();
  for (;;) {
  }
}

using Vector = void (*)();
struct VectorTable {
  void* initial_sp;
  Vector core[15];  // Reset, NMI, HardFault, MemManage, BusFault, UsageFault, 4 x reserved,
                    // SVCall, DebugMonitor, reserved, PendSV, SysTick
  Vector irq[82];
};

constexpr VectorTable make_table() {
  VectorTable t{};
  t.initial_sp = &_estack;  // the address of a static object is a constant expression
  for (auto& v : t.core) v = &airdock_default_handler;
  t.core[0] = &Reset_Handler;
  t.core[6] = t.core[7] = t.core[8] = t.core[9] = t.core[12] = nullptr;  // reserved slots
  t.core[14] = &SysTick_Handler;
  for (auto& v : t.irq) v = &airdock_default_handler;
  return t;
}

// QEMU and the core take SP and PC from here at reset (VTOR = 0, flash aliased at 0).
__attribute__((section(".isr_vector"), used)) constexpr VectorTable g_vector_table = make_table();
