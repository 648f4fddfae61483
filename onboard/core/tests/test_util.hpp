// SPDX-License-Identifier: MIT
// Small helpers shared by the core tests: a deterministic RNG wrapper.
#pragma once

#include <cstdint>
#include <random>

#include "airdock/core/types.hpp"

namespace airdock::core::test {

class Rng {
 public:
  explicit Rng(std::uint32_t seed) : g_(seed) {}
  double uni(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(g_); }
  double gauss(double sigma = 1.0) { return std::normal_distribution<double>(0.0, sigma)(g_); }
  Vec3 uni3(const Vec3& lo, const Vec3& hi) {
    return {uni(lo.x(), hi.x()), uni(lo.y(), hi.y()), uni(lo.z(), hi.z())};
  }
  Vec3 gauss3(double sigma) { return {gauss(sigma), gauss(sigma), gauss(sigma)}; }

 private:
  std::mt19937 g_;
};

}  // namespace airdock::core::test
