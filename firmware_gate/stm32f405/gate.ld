/* SPDX-License-Identifier: MIT */
/* STM32F405RG (RM0090 §2.3): 1 MiB flash at 0x08000000 (aliased at 0 on boot), 112+16 KiB SRAM
 * at 0x20000000. The gate's budget is far smaller than the chip: AIRDOCK_FLASH_BUDGET and
 * AIRDOCK_RAM_BUDGET (set with --defsym by CMake: 32 KiB / 8 KiB for the flight and bench images)
 * are checked here at link time, and so is the absence of any heap allocator. Flash sectors 0-1
 * (2 x 16 KiB) hold the image; sector 2 (0x08008000, 16 KiB) holds the calibration. */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}

_stack_size = DEFINED(AIRDOCK_STACK_SIZE) ? AIRDOCK_STACK_SIZE : 2048;
_flash_budget = DEFINED(AIRDOCK_FLASH_BUDGET) ? AIRDOCK_FLASH_BUDGET : 0x100000;
_ram_budget = DEFINED(AIRDOCK_RAM_BUDGET) ? AIRDOCK_RAM_BUDGET : 0x20000;
_no_heap = DEFINED(AIRDOCK_NO_HEAP) ? 1 : 0;
/* Calibration sector (RM0090 table 5: sector 2, 16 KiB); the budget keeps the image below it. */
_calib_start = 0x08008000;
_calib_size = 0x4000;

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH
  .text :
  {
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
    __preinit_array_start = .; KEEP(*(.preinit_array)) __preinit_array_end = .;
    __init_array_start = .; KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array)) __init_array_end = .;
    . = ALIGN(4);
  } > FLASH
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH
  /* Code that must run while the flash is busy (the sector erase wait, stm32/flash.hpp): stored
   * in flash, copied to SRAM by Reset_Handler before anything else runs. */
  _siramfunc = LOADADDR(.ramfunc);
  .ramfunc :
  {
    . = ALIGN(4);
    _sramfunc = .;
    *(.ramfunc .ramfunc.*)
    . = ALIGN(4);
    _eramfunc = .;
  } > RAM AT > FLASH
  _sidata = LOADADDR(.data);
  .data :
  {
    _sdata = .;
    *(.data .data.*)
    . = ALIGN(4);
    _edata = .;
  } > RAM AT > FLASH
  .bss (NOLOAD) :
  {
    _sbss = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(8);
    _ebss = .;
  } > RAM
  .stack (NOLOAD) :
  {
    . = ALIGN(8);
    _sstack = .;
    . += _stack_size;
    _estack = .;
  } > RAM
  /DISCARD/ : { *(.ARM.attributes) }
}

_flash_used = SIZEOF(.isr_vector) + SIZEOF(.text) + SIZEOF(.ARM.exidx) + SIZEOF(.ramfunc) +
              SIZEOF(.data);
_ram_used = _estack - ORIGIN(RAM);
ASSERT(_flash_used <= _flash_budget,
       "airdock: image exceeds its flash budget")
ASSERT(_ram_used <= _ram_budget,
       "airdock: data + bss + stack exceed the RAM budget")
/* No heap on the gate: the images link with --wrap for every allocator entry point
 * (cmake/GateImage.cmake) and nothing defines the __wrap_ symbols, so any code that survives
 * --gc-sections and calls malloc/free/new/delete fails to link with "undefined reference to
 * __wrap_...". (A DEFINED() test here would also trip on library objects that are pulled in
 * and then garbage-collected, such as newlib's printf behind common's unused to_text().) */
