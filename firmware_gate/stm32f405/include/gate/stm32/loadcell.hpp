// SPDX-License-Identifier: MIT
// Load-cell front ends.
// Hx711 (Avia HX711 datasheet, "Serial Interface"): DOUT low = a conversion is ready (10 or
// 80 Hz by the RATE pin). Read: 24 PD_SCK pulses shift the two's-complement result MSB first,
// a 25th selects channel A, gain 128 for the next conversion. PD_SCK high must stay < 50 us
// (>= 60 us powers the chip down), so the caller runs read() with interrupts masked
// (Bus::irq_save/irq_restore); each half period is >= 0.2 us (`half_period_spins`).
// ready() is the only "wait": the gate never blocks on it; a load cell that never becomes ready
// is the logic's disconnect timeout, and 0x7FFFFF / 0x800000 are its saturation rails.
// FastAdc (RM0090 §13): ADC1 single conversion, software start, 12-bit right aligned, 84-cycle
// sampling of the instrumentation amplifier; EOC polled with a bound (kAdcTimeout).
#pragma once

#include "gate/stm32/bus.hpp"
#include "gate/stm32/gpio.hpp"
#include "gate/stm32/rm0090.hpp"

namespace airdock::gate::stm32 {

template <class Bus>
class Hx711 {
 public:
  Hx711(Bus& b, Pin dout, Pin sck, std::uint32_t half_period_spins = 40)
      : b_(b), dout_(dout), sck_(sck), spins_(half_period_spins) {}
  void init() {
    gpio_config(b_, dout_, PinMode::kInput, Pull::kUp);
    gpio_write(b_, sck_, false);
    gpio_config(b_, sck_, PinMode::kOutput);
  }
  [[nodiscard]] bool ready() { return !gpio_read(b_, dout_); }
  // Reads one conversion (call only when ready()). Returns the sign-extended 24-bit value.
  std::int32_t read() {
    const std::uint32_t key = b_.irq_save();
    std::uint32_t v = 0;
    for (int i = 0; i < 24; ++i) {
      gpio_write(b_, sck_, true);
      b_.spin(spins_);
      v = (v << 1) | (gpio_read(b_, dout_) ? 1u : 0u);
      gpio_write(b_, sck_, false);
      b_.spin(spins_);
    }
    gpio_write(b_, sck_, true);  // 25th pulse: channel A, gain 128
    b_.spin(spins_);
    gpio_write(b_, sck_, false);
    b_.irq_restore(key);
    if (v & 0x800000u) v |= 0xFF000000u;
    return static_cast<std::int32_t>(v);
  }

 private:
  Bus& b_;
  Pin dout_, sck_;
  std::uint32_t spins_;
};

template <class Bus>
class FastAdc {
 public:
  FastAdc(Bus& b, Pin pin, std::uint32_t channel) : b_(b), pin_(pin), ch_(channel) {}
  void init() {
    using namespace rm;
    gpio_config(b_, pin_, PinMode::kAnalog);
    set_bits(b_, rcc::APB2ENR, rcc::APB2ENR_ADC1);
    b_.write(adc::CR1, 0);                   // 12-bit, no scan
    b_.write(adc::SMPR2, 4u << (3u * ch_));  // 84 cycles
    b_.write(adc::SQR1, 0);                  // one conversion
    b_.write(adc::SQR3, ch_);
    b_.write(adc::CR2, adc::CR2_ADON);
  }
  Expected<std::int32_t, DriverError> read() { return read_channel(ch_); }
  // One conversion of another ADC1 channel (its pin configured analog by the caller).
  Expected<std::int32_t, DriverError> read_channel(std::uint32_t ch) {
    using namespace rm;
    b_.write(adc::SQR3, ch);
    set_bits(b_, adc::CR2, adc::CR2_SWSTART);
    if (!poll(b_, adc::SR, adc::SR_EOC, adc::SR_EOC, kPollShort)) {
      return unexpected(DriverError::kAdcTimeout);
    }
    return static_cast<std::int32_t>(b_.read(adc::DR) & 0xFFFu);  // reading DR clears EOC
  }

 private:
  Bus& b_;
  Pin pin_;
  std::uint32_t ch_;
};

}  // namespace airdock::gate::stm32
