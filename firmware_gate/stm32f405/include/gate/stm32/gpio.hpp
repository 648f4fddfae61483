// SPDX-License-Identifier: MIT
// GPIO configuration (RM0090 §8.3-8.4). No waits, so no failures: a port clock is enabled in
// RCC_AHB1ENR before its registers are written (§7.3.10).
#pragma once

#include "gate/stm32/bus.hpp"
#include "gate/stm32/rm0090.hpp"

namespace airdock::gate::stm32 {

enum class PinMode : std::uint32_t { kInput = 0, kOutput = 1, kAlternate = 2, kAnalog = 3 };
enum class Pull : std::uint32_t { kNone = 0, kUp = 1, kDown = 2 };

struct Pin {
  std::uint8_t port;  // 0 = A, 1 = B, 2 = C ...
  std::uint8_t pin;   // 0..15
};

template <class Bus>
void gpio_config(Bus& b, Pin p, PinMode mode, Pull pull = Pull::kNone, std::uint32_t af = 0) {
  using namespace rm;
  set_bits(b, rcc::AHB1ENR, 1u << p.port);
  const std::uint32_t base = gpio::base(p.port);
  const std::uint32_t sh2 = 2u * p.pin;
  if (mode == PinMode::kAlternate) {
    const std::uint32_t afr = p.pin < 8 ? gpio::AFRL : gpio::AFRH;
    const std::uint32_t sh4 = 4u * (p.pin % 8u);
    modify(b, base + afr, 0xFu << sh4, (af & 0xFu) << sh4);
  }
  modify(b, base + gpio::OSPEEDR, 3u << sh2, 2u << sh2);  // high speed (fast edges for CAN/PWM)
  modify(b, base + gpio::PUPDR, 3u << sh2, static_cast<std::uint32_t>(pull) << sh2);
  modify(b, base + gpio::MODER, 3u << sh2, static_cast<std::uint32_t>(mode) << sh2);
}

template <class Bus>
void gpio_write(Bus& b, Pin p, bool high) {
  // BSRR: atomic set (low half) / reset (high half), no read-modify-write.
  b.write(rm::gpio::base(p.port) + rm::gpio::BSRR, high ? (1u << p.pin) : (1u << (p.pin + 16u)));
}

template <class Bus>
bool gpio_read(Bus& b, Pin p) {
  return (b.read(rm::gpio::base(p.port) + rm::gpio::IDR) >> p.pin) & 1u;
}

}  // namespace airdock::gate::stm32
