// SPDX-License-Identifier: MIT
// airdock::world::Rng: the bench's only source of randomness. A xoshiro256** generator seeded
// through splitmix64, with its own uniform and Gaussian draws (not <random>'s distributions, whose
// algorithms differ between standard libraries) so that a seed gives the same trial everywhere.
// Contract: same seed and same call sequence -> same numbers. stream(id) derives an independent
// generator for one consumer (wind, each GNSS receiver, ...), so adding draws to one consumer
// never shifts the numbers of another. No globals; not thread-safe per instance (one per trial).
#pragma once

#include <cstdint>

namespace airdock::world {

class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  // An independent generator for consumer `id`, derived from this generator's seed (not from its
  // current position), so it does not depend on how many numbers were drawn before.
  [[nodiscard]] Rng stream(std::uint64_t id) const;

  std::uint64_t next_u64();
  double uniform();                      // [0, 1)
  double uniform(double lo, double hi);  // [lo, hi)
  double normal();                       // N(0, 1), Box-Muller with a cached second value
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  bool bernoulli(double p) { return uniform() < p; }
  [[nodiscard]] std::uint64_t seed() const { return seed_; }

 private:
  std::uint64_t seed_;
  std::uint64_t s_[4];
  bool have_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace airdock::world
