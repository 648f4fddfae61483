// SPDX-License-Identifier: MIT
// Internal: create/destroy pairs of Debian's apriltag families by name.
#pragma once

#include <string>

#include <apriltag/apriltag.h>

namespace airdock::perception::detail {

struct FamilyFns {
  apriltag_family_t* (*create)() = nullptr;
  void (*destroy)(apriltag_family_t*) = nullptr;
};

// nullptr members for an unknown name.
FamilyFns family_fns(const std::string& name);

}  // namespace airdock::perception::detail
