// SPDX-License-Identifier: MIT
// Load-cell front ends.
// Hx711 (Avia HX711 datasheet, "Serial Interface"): DOUT low = a conversion is ready (10 or
// 80 Hz by the RATE pin). Read: 24 PD_SCK pulses shift the two's-complement result MSB first,
// a 25th selects channel A, gain 128 for the next conversion. PD_SCK high must stay < 50 us
// (>= 60 us powers the chip down), so the caller runs read() with interrupts masked
// (Bus::irq_save/irq_restore); each half period is >= 0.2 us (`half_period_spins`).
// ready() is the only "wait": the gate never blocks on it; a load cell that never becomes ready
// is the logic's disconnect timeout, and 0x7FFFFF / 0x800000 are its saturation rails.
// FastAdc (RM0090 §13): ADC1 single conversion, software start, 12-bit right aligned; EOC
// polled with a bound (kAdcTimeout). Also reads the servo-feedback potentiometer (channel 1).
//  - ADC clock: ADCCLK = PCLK2 / ADCPRE (ADC_CCR, RM0090 §13.13.16) must not exceed
//    f_ADC max = 36 MHz (datasheet DS8626, ADC characteristics, VDDA 2.4-3.6 V); the reset
//    value /2 gives 42 MHz from the 84 MHz PCLK2. adc_prescaler() picks the smallest of /2, /4,
//    /6, /8 within the limit from the PCLK2 the chip actually runs on: /4 = 21 MHz on the PLL,
//    /2 = 8 MHz on the HSI fallback.
//  - Sample time: every channel of SMPR2 gets 84 ADCCLK cycles (code 4, RM0090 §13.13.5). The
//    datasheet's R_AIN max formula (equation 1 under the ADC characteristics, error < 1/4 LSB):
//    R_AIN <= (k - 0.5) / (f_ADC x C_ADC x ln(2^(N+2))) - R_ADC, N = 12, R_ADC <= 6 kOhm,
//    C_ADC 4 pF typ / 7 pF max: at 21 MHz, 84 cycles allow 52 kOhm with 7 pF (96 kOhm with
//    4 pF). A servo potentiometer of up to 10 kOhm shows at most R/4 = 2.5 kOhm at its wiper;
//    the reset value (3 cycles) allows less than 0 Ohm at 21 MHz, i.e. no source at all.
//    Conversion: (84 + 12) / 21 MHz = 4.6 us.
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

inline constexpr std::uint32_t kAdcMaxHz = 36'000'000;  // datasheet f_ADC max, VDDA >= 2.4 V
struct AdcPrescaler {
  std::uint32_t code;  // ADC_CCR.ADCPRE
  std::uint32_t adc_hz;
};
constexpr AdcPrescaler adc_prescaler(std::uint32_t pclk2_hz) {
  for (std::uint32_t code = 0; code < 3; ++code) {
    if (pclk2_hz / (2u * (code + 1u)) <= kAdcMaxHz) return {code, pclk2_hz / (2u * (code + 1u))};
  }
  return {3u, pclk2_hz / 8u};
}
inline constexpr std::uint32_t kAdcSampleCode = 4;  // 84 cycles (SMPR codes: RM0090 §13.13.5)
constexpr std::uint32_t smpr2_all(std::uint32_t code) {
  std::uint32_t v = 0;
  for (std::uint32_t ch = 0; ch < 10; ++ch) v |= code << (3u * ch);
  return v;
}

template <class Bus>
class FastAdc {
 public:
  FastAdc(Bus& b, Pin pin, std::uint32_t channel) : b_(b), pin_(pin), ch_(channel) {}
  void init(std::uint32_t pclk2_hz) {
    using namespace rm;
    gpio_config(b_, pin_, PinMode::kAnalog);
    set_bits(b_, rcc::APB2ENR, rcc::APB2ENR_ADC1);
    // ADCPRE is written while the ADC is off (ADON = 0 after reset; RM0090 §13.13.16).
    modify(b_, adc::CCR, adc::CCR_ADCPRE_MASK,
           adc_prescaler(pclk2_hz).code << adc::CCR_ADCPRE_SHIFT);
    b_.write(adc::CR1, 0);                            // 12-bit, no scan
    b_.write(adc::SMPR2, smpr2_all(kAdcSampleCode));  // 84 cycles on every channel 0..9
    b_.write(adc::SQR1, 0);                           // one conversion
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
