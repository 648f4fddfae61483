// SPDX-License-Identifier: MIT
// Backup domain (RM0090 §5.1.2, §26.6.20) and reset cause (RCC_CSR, §7.3.21).
// The latched CLOSED state lives in RTC_BKP0R as a magic word, so a watchdog or brown-out reset
// resumes the closed pulse at once; RTC_BKP1R counts boots. Access needs the PWR clock and
// PWR_CR.DBP; backup registers keep their value across every reset but a backup-domain reset
// (or losing VDD and VBAT).
// Reset cause: RCC_CSR flags read at boot, then cleared with RMVF so the next boot sees only its
// own cause. The bits map 1:1 onto gatecan::ResetCause.
#pragma once

#include "gate/stm32/bus.hpp"
#include "gate/stm32/rm0090.hpp"

namespace airdock::gate::stm32 {

inline constexpr std::uint32_t kLatchClosedMagic = 0xC105EDu ^ 0xA1D0C000u;
inline constexpr std::uint32_t kLatchOpenMagic = 0x0BE70000u;

template <class Bus>
class Backup {
 public:
  explicit Backup(Bus& b) : b_(b) {}
  void init() {
    using namespace rm;
    set_bits(b_, rcc::APB1ENR, rcc::APB1ENR_PWR);
    set_bits(b_, pwr::CR, pwr::CR_DBP);
  }
  [[nodiscard]] bool latched_closed() { return b_.read(rm::bkp::reg(0)) == kLatchClosedMagic; }
  void set_latched_closed(bool closed) {
    b_.write(rm::bkp::reg(0), closed ? kLatchClosedMagic : kLatchOpenMagic);
  }
  // Increments and returns the boot counter.
  std::uint32_t count_boot() {
    const std::uint32_t n = b_.read(rm::bkp::reg(1)) + 1u;
    b_.write(rm::bkp::reg(1), n);
    return n;
  }

 private:
  Bus& b_;
};

// gatecan::ResetCause bits: 0 PowerOn, 1 Pin, 2 Software, 3 IWDG, 4 WWDG, 5 LowPower, 6 Brownout.
template <class Bus>
std::uint32_t read_and_clear_reset_cause(Bus& b) {
  using namespace rm;
  const std::uint32_t csr = b.read(rcc::CSR);
  std::uint32_t cause = 0;
  if (csr & rcc::CSR_PORRSTF) cause |= 1u << 0;
  if (csr & rcc::CSR_PINRSTF) cause |= 1u << 1;
  if (csr & rcc::CSR_SFTRSTF) cause |= 1u << 2;
  if (csr & rcc::CSR_IWDGRSTF) cause |= 1u << 3;
  if (csr & rcc::CSR_WWDGRSTF) cause |= 1u << 4;
  if (csr & rcc::CSR_LPWRRSTF) cause |= 1u << 5;
  if (csr & rcc::CSR_BORRSTF) cause |= 1u << 6;
  set_bits(b, rcc::CSR, rcc::CSR_RMVF);
  return cause;
}

}  // namespace airdock::gate::stm32
