// SPDX-License-Identifier: MIT
// The gate logic's test vectors: table-driven scenarios over gate::step that build without
// GoogleTest, so the same vectors run on the host (gtest wrapper, label `gate`) and on the
// Cortex-M4 in QEMU (semihosting image, label `gate-qemu`). Each vector returns through
// VectorCtx the first failed check (expression text and line); no heap, no exceptions.
#pragma once

#include <cstddef>

namespace airdock::gate::vectors {

struct VectorCtx {
  const char* failed_expr = nullptr;
  int failed_line = 0;
  unsigned checks = 0;
  // Called around every gate::step of a vector when set (the QEMU image marks instruction-count
  // windows with it); nullptr on the host.
  void (*before_step)() = nullptr;
  void (*after_step)() = nullptr;
};

struct Vector {
  const char* name;
  void (*run)(VectorCtx&);
};

extern const Vector kVectors[];
extern const std::size_t kNumVectors;

}  // namespace airdock::gate::vectors
