// SPDX-License-Identifier: MIT
// Independent watchdog (RM0090 §21.3): LSI ~32 kHz, prescaler /8 -> 4 kHz, reload 400 -> ~100 ms
// (LSI is 17..47 kHz: 68..188 ms). Sequence: LSION -> wait LSIRDY; KR = 0x5555 (unlock PR/RLR);
// PR, RLR; wait until SR.PVU and SR.RVU are clear (the values crossed into the LSI domain);
// KR = 0xAAAA (reload); KR = 0xCCCC (start). Once started it cannot be stopped.
#pragma once

#include "gate/stm32/bus.hpp"
#include "gate/stm32/rm0090.hpp"

namespace airdock::gate::stm32 {

inline constexpr std::uint32_t kIwdgPrescalerCode = 1;  // /8
inline constexpr std::uint32_t kIwdgReload = 400;
static_assert(kIwdgReload <= 0xFFF);

template <class Bus>
Status iwdg_start(Bus& b) {
  using namespace rm;
  set_bits(b, rcc::CSR, rcc::CSR_LSION);
  if (!poll(b, rcc::CSR, rcc::CSR_LSIRDY, rcc::CSR_LSIRDY, kPollShort)) {
    return unexpected(DriverError::kLsiTimeout);
  }
  b.write(iwdg::KR, iwdg::KEY_ACCESS);
  b.write(iwdg::PR, kIwdgPrescalerCode);
  b.write(iwdg::RLR, kIwdgReload);
  if (!poll(b, iwdg::SR, iwdg::SR_PVU | iwdg::SR_RVU, 0u, kPollShort)) {
    return unexpected(DriverError::kIwdgTimeout);
  }
  b.write(iwdg::KR, iwdg::KEY_RELOAD);
  b.write(iwdg::KR, iwdg::KEY_START);
  return {};
}

template <class Bus>
void iwdg_kick(Bus& b) {
  b.write(rm::iwdg::KR, rm::iwdg::KEY_RELOAD);
}

}  // namespace airdock::gate::stm32
