// SPDX-License-Identifier: MIT
// AprilTag families by name (tag36h11, tag25h9, tag16h5, tagStandard41h12) and the bitmap of one
// tag, from Debian's apriltag 3.3. The bitmap includes the family's own one-cell white ring
// (total_width cells per side; for tag36h11 10 cells: white ring, 8-cell black border, data).
// Pixels are 0 (black) or 255 (white), row-major, row 0 at the top of the printed tag.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "airdock/expected.hpp"

namespace airdock::perception {

struct TagBitmap {
  int total_width = 0;      // cells per side of the bitmap
  int width_at_border = 0;  // cells per side of the black border square (the "tag size")
  std::vector<std::uint8_t> pixels;
};

enum class TagFamilyError { kUnknownFamily, kBadId };

bool known_family(const std::string& name);
Expected<TagBitmap, TagFamilyError> tag_bitmap(const std::string& family, int id);

}  // namespace airdock::perception
