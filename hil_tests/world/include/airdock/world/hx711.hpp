// SPDX-License-Identifier: MIT
// airdock::world::Hx711Settling: the HX711 load-cell ADC's digital filter as the world's strain
// gauge signal passes through it before the gate samples a conversion. The HX711 datasheet
// (Avia Semiconductor, "24-Bit Analog-to-Digital Converter (ADC) for Weigh Scales", Electrical
// Characteristics) gives an output settling time of 400 ms at the 10 Hz data rate and 50 ms at
// 80 Hz: four conversion periods. A sigma-delta converter's sinc^4 decimation filter has exactly
// that step response (four cascaded averages over one conversion period each), so that is the
// model: a step of force reaches the output in 4 periods (50 ms at 80 Hz), half of it after 2.
// Input: the force (N) at the world's step rate; output: the filtered force the next conversion
// reads. Pure; no allocation after construction. Errors: none (rate and step clamped to >= 1
// sample per period).
#pragma once

#include <array>
#include <vector>

namespace airdock::world {

class Hx711Settling {
 public:
  // data_rate_hz: 10 or 80 (the board's RATE pin); step_s: the world's step.
  Hx711Settling(double data_rate_hz, double step_s);
  // One world step: pushes the force and returns the filter's output.
  double step(double force_n);
  [[nodiscard]] double settling_s() const { return 4.0 * static_cast<double>(n_) * step_s_; }

 private:
  int n_;  // samples per conversion period
  double step_s_;
  std::array<std::vector<double>, 4> ring_;  // one boxcar per stage
  std::array<double, 4> sum_{};
  int pos_ = 0;
  bool primed_ = false;
};

}  // namespace airdock::world
