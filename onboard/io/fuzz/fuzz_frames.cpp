// SPDX-License-Identifier: MIT
// libFuzzer harness: the camera frame stream's datagram decoder and assembler. The input is cut
// into datagrams (a length byte each); every datagram goes to one assembler. Properties: no crash
// or UB; a completed frame has the size its header gave; a frame re-encoded from a completed one
// re-assembles to the same bytes.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "airdock/io/frame_stream.hpp"

using namespace airdock::io::frames;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FrameAssembler a;
  std::size_t i = 0;
  while (i < size) {
    // Datagram length: one byte x 4, so headers (32 B) and small frames both fit.
    const std::size_t len = static_cast<std::size_t>(data[i]) * 4;
    ++i;
    const std::size_t n = len < size - i ? len : size - i;
    auto p = a.push({data + i, n});
    i += n;
    if (!p || !p->has_frame) continue;
    const FrameView& f = p->frame;
    if (f.width <= 0 || f.height <= 0 || f.stride != f.width) __builtin_trap();
    const std::span<const std::uint8_t> img(f.data, static_cast<std::size_t>(f.width * f.height));
    const auto again =
        encode_frame(img, static_cast<std::uint16_t>(f.width), static_cast<std::uint16_t>(f.height),
                     f.frame_seq + 1, f.t_capture_us);
    FrameAssembler b;
    bool done = false;
    for (const auto& d : again) {
      auto q = b.push(d);
      if (!q) __builtin_trap();
      if (q->has_frame) {
        done = std::memcmp(q->frame.data, img.data(), img.size()) == 0;
      }
    }
    if (!done) __builtin_trap();
  }
  return 0;
}
