// SPDX-License-Identifier: MIT
#include "semihost.hpp"

namespace airdock::gate::semihost {
namespace {

std::uint32_t call(std::uint32_t op, const void* arg) {
  register std::uint32_t r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace

void write(const char* text) {
  call(0x04, text);
}

void write_u32(std::uint32_t v) {
  char buf[12];
  int i = 11;
  buf[i] = '\0';
  do {
    buf[--i] = static_cast<char>('0' + v % 10u);
    v /= 10u;
  } while (v != 0 && i > 0);
  write(&buf[i]);
}

void write_i32(std::int32_t v) {
  if (v < 0) {
    write("-");
    write_u32(static_cast<std::uint32_t>(-static_cast<std::int64_t>(v)));
  } else {
    write_u32(static_cast<std::uint32_t>(v));
  }
}

bool cmdline(char* buf, std::uint32_t cap) {
  struct {
    char* ptr;
    std::uint32_t len;
  } block{buf, cap};
  return call(0x15, &block) == 0;
}

void exit(std::uint32_t code) {
  // ADP_Stopped_ApplicationExit (0x20026) with the status as subcode.
  const std::uint32_t block[2] = {0x20026u, code};
  call(0x20, block);
  for (;;) {
  }
}

}  // namespace airdock::gate::semihost
