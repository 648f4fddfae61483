// SPDX-License-Identifier: MIT
#include "airdock/perception/tag_family.hpp"

#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagStandard41h12.h>

#include "tag_family_internal.hpp"

namespace airdock::perception {
namespace detail {

FamilyFns family_fns(const std::string& name) {
  if (name == "tag36h11") return {tag36h11_create, tag36h11_destroy};
  if (name == "tag25h9") return {tag25h9_create, tag25h9_destroy};
  if (name == "tag16h5") return {tag16h5_create, tag16h5_destroy};
  if (name == "tagStandard41h12") return {tagStandard41h12_create, tagStandard41h12_destroy};
  return {};
}

}  // namespace detail

bool known_family(const std::string& name) {
  return detail::family_fns(name).create != nullptr;
}

Expected<TagBitmap, TagFamilyError> tag_bitmap(const std::string& family, int id) {
  const detail::FamilyFns fns = detail::family_fns(family);
  if (fns.create == nullptr) return unexpected(TagFamilyError::kUnknownFamily);
  apriltag_family_t* fam = fns.create();
  if (id < 0 || static_cast<std::uint32_t>(id) >= fam->ncodes) {
    fns.destroy(fam);
    return unexpected(TagFamilyError::kBadId);
  }
  image_u8_t* im = apriltag_to_image(fam, id);
  TagBitmap out;
  out.total_width = fam->total_width;
  out.width_at_border = fam->width_at_border;
  out.pixels.resize(static_cast<std::size_t>(im->width * im->height));
  for (int r = 0; r < im->height; ++r) {
    for (int c = 0; c < im->width; ++c) {
      out.pixels[static_cast<std::size_t>(r * im->width + c)] = im->buf[r * im->stride + c];
    }
  }
  image_u8_destroy(im);  // libapriltag-utils (not listed by apriltag.pc)
  fns.destroy(fam);
  return out;
}

}  // namespace airdock::perception
