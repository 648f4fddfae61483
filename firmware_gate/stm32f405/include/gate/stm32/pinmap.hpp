// SPDX-License-Identifier: MIT
// Pin map of the reference gate board (DESIGN §5; wiring in docs/flashing.md): an STM32F405RG
// with an 8 MHz HSE crystal. Alternate-function numbers from the STM32F405 datasheet table 9.
#pragma once

#include "gate/stm32/gpio.hpp"

namespace airdock::gate::stm32::pins {

constexpr std::uint8_t kPortA = 0, kPortB = 1, kPortC = 2;

constexpr Pin kCanRx{kPortB, 8};  // CAN1_RX, AF9 -> SN65HVD230 R
constexpr Pin kCanTx{kPortB, 9};  // CAN1_TX, AF9 -> SN65HVD230 D
constexpr std::uint32_t kCanAf = 9;

constexpr Pin kServoPwm{kPortA, 6};  // TIM3_CH1, AF2 -> servo signal (via 3.3->5 V buffer)
constexpr std::uint32_t kServoAf = 2;

constexpr Pin kHx711Dout{kPortC, 0};  // HX711 DOUT (input, pull-up)
constexpr Pin kHx711Sck{kPortC, 1};   // HX711 PD_SCK (push-pull output)

constexpr Pin kFastAdc{kPortA, 0};  // ADC123_IN0 <- instrumentation amplifier (INA125 class)
constexpr std::uint32_t kFastAdcChannel = 0;
constexpr Pin kServoFeedback{kPortA, 1};  // ADC123_IN1 <- servo potentiometer tap (optional)
constexpr std::uint32_t kServoFeedbackChannel = 1;
constexpr Pin kLatchSwitch{kPortC, 2};  // limit switch to GND, closed = low (optional)
constexpr Pin kStatusLed{kPortC, 13};   // active low
// SWD: PA13 SWDIO, PA14 SWCLK (ST-Link), NRST.

}  // namespace airdock::gate::stm32::pins
