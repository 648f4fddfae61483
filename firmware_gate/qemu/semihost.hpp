// SPDX-License-Identifier: MIT
// ARM semihosting (ARM DUI 0471, "Semihosting operations") for the QEMU test images: console
// output and the exit status that qemu-system-arm returns to ctest. Needs
// -semihosting-config enable=on,target=native; without it the first BKPT 0xAB faults.
// No newlib: each call is one BKPT with the operation in r0 and the argument in r1.
#pragma once

#include <cstdint>

namespace airdock::gate::semihost {

void write(const char* text);     // SYS_WRITE0 (0x04)
void write_u32(std::uint32_t v);  // decimal
void write_i32(std::int32_t v);
// SYS_GET_CMDLINE (0x15): the words after the image name (-semihosting-config ...,arg=...).
// Returns false when the host gives none.
bool cmdline(char* buf, std::uint32_t cap);
[[noreturn]] void exit(std::uint32_t code);  // SYS_EXIT_EXTENDED (0x20): qemu exits with `code`

}  // namespace airdock::gate::semihost
