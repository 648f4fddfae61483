// SPDX-License-Identifier: MIT
// A register fake for the STM32F405 drivers on the host. Registers are a sparse map (reset value
// 0); every access is logged in order (runs of identical reads are folded into one entry with a
// count, so a failing 8-million-iteration poll stays small). A Stm32Model on top answers the
// hardware handshakes the drivers wait for (HSERDY after HSEON, INAK after INRQ, ...); any flag
// listed in `never` is never set, so each bounded poll can be shown to give up.
#pragma once

#include <cstdint>
#include <functional>
#include <set>
#include <unordered_map>
#include <utility>
#include <vector>

namespace airdock::gate::test {

class FakeBus {
 public:
  struct Access {
    bool write;
    std::uint32_t addr;
    std::uint32_t value;
    std::uint32_t count;
  };

  std::uint32_t read(std::uint32_t a) {
    std::uint32_t v = regs[a];
    if (on_read) v = on_read(a, v);
    if (!log.empty() && !log.back().write && log.back().addr == a && log.back().value == v) {
      ++log.back().count;
    } else {
      log.push_back({false, a, v, 1});
    }
    return v;
  }
  void write(std::uint32_t a, std::uint32_t v) {
    log.push_back({true, a, v, 1});
    regs[a] = v;
    if (on_write) on_write(a, v);
  }
  std::uint32_t irq_save() {
    ++irq_saves;
    irq_masked = true;
    return 0;
  }
  void irq_restore(std::uint32_t) { irq_masked = false; }
  void spin(std::uint32_t n) { spins += n; }

  // Index of the first write to `addr` at or after `from` whose value has all `bits` set
  // (bits = 0: any write); -1 if none.
  [[nodiscard]] long first_write(std::uint32_t addr, std::uint32_t bits = 0, long from = 0) const {
    for (long i = from; i < static_cast<long>(log.size()); ++i) {
      const Access& x = log[static_cast<std::size_t>(i)];
      if (x.write && x.addr == addr && (x.value & bits) == bits) return i;
    }
    return -1;
  }
  [[nodiscard]] long first_write_value(std::uint32_t addr, std::uint32_t value) const {
    for (long i = 0; i < static_cast<long>(log.size()); ++i) {
      const Access& x = log[static_cast<std::size_t>(i)];
      if (x.write && x.addr == addr && x.value == value) return i;
    }
    return -1;
  }
  [[nodiscard]] std::uint64_t reads_of(std::uint32_t addr) const {
    std::uint64_t n = 0;
    for (const Access& x : log) n += (!x.write && x.addr == addr) ? x.count : 0;
    return n;
  }
  [[nodiscard]] int writes_to(std::uint32_t addr) const {
    int n = 0;
    for (const Access& x : log) n += (x.write && x.addr == addr) ? 1 : 0;
    return n;
  }

  std::unordered_map<std::uint32_t, std::uint32_t> regs;
  std::vector<Access> log;
  std::function<std::uint32_t(std::uint32_t, std::uint32_t)> on_read;
  std::function<void(std::uint32_t, std::uint32_t)> on_write;
  int irq_saves = 0;
  bool irq_masked = false;
  std::uint64_t spins = 0;
};

}  // namespace airdock::gate::test
