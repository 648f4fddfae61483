// SPDX-License-Identifier: MIT
#include "airdock/io/frame_stream.hpp"

#include <algorithm>
#include <cstring>

#include "airdock/le_bytes.hpp"

namespace airdock::io::frames {

namespace {

constexpr std::array<std::uint8_t, 4> kMagic{'A', 'D', 'F', 'R'};

std::size_t payload_len(std::size_t frame_bytes, std::size_t chunk) {
  const std::size_t begin = chunk * kChunkPayload;
  return std::min(kChunkPayload, frame_bytes - begin);
}
// Serial-number comparison (RFC 1982 style): a is newer than b.
bool newer(std::uint32_t a, std::uint32_t b) {
  return a != b && static_cast<std::int32_t>(a - b) > 0;
}

}  // namespace

const char* to_string(FrameWireError e) {
  switch (e) {
    case FrameWireError::Truncated:
      return "truncated datagram (shorter than the frame header)";
    case FrameWireError::BadMagic:
      return "bad magic (not an ADFR frame datagram)";
    case FrameWireError::BadVersion:
      return "unknown frame stream version";
    case FrameWireError::BadFormat:
      return "unsupported pixel format (GRAY8 only)";
    case FrameWireError::BadGeometry:
      return "bad frame geometry (width/height/reserved)";
    case FrameWireError::BadChunk:
      return "bad chunk (count, index or payload length)";
    case FrameWireError::Inconsistent:
      return "chunk disagrees with its frame (size or time)";
    case FrameWireError::Duplicate:
      return "duplicate chunk";
    case FrameWireError::Stale:
      return "chunk of a finished or older frame";
    case FrameWireError::kCount:
      break;
  }
  return "unknown frame stream error";
}

std::size_t chunk_count(std::uint16_t width, std::uint16_t height) {
  const std::size_t n = static_cast<std::size_t>(width) * height;
  return (n + kChunkPayload - 1) / kChunkPayload;
}

std::vector<std::vector<std::uint8_t>> encode_frame(std::span<const std::uint8_t> image,
                                                    std::uint16_t width, std::uint16_t height,
                                                    std::uint32_t frame_seq,
                                                    micros_t t_capture_us) {
  std::vector<std::vector<std::uint8_t>> out;
  const std::size_t n = static_cast<std::size_t>(width) * height;
  if (n == 0 || width > kMaxWidth || height > kMaxHeight || image.size() != n) return out;
  const std::size_t chunks = chunk_count(width, height);
  out.reserve(chunks);
  for (std::size_t k = 0; k < chunks; ++k) {
    std::vector<std::uint8_t> d;
    const std::size_t len = payload_len(n, k);
    d.reserve(kHeaderLen + len);
    d.insert(d.end(), kMagic.begin(), kMagic.end());
    le::put(d, kVersion, 1);
    le::put(d, kFormatGray8, 1);
    le::put(d, k, 2);
    le::put(d, chunks, 2);
    le::put(d, width, 2);
    le::put(d, height, 2);
    le::put(d, 0, 2);
    le::put(d, frame_seq, 4);
    le::put(d, static_cast<std::uint64_t>(t_capture_us), 8);
    const auto first = image.begin() + static_cast<std::ptrdiff_t>(k * kChunkPayload);
    d.insert(d.end(), first, first + static_cast<std::ptrdiff_t>(len));
    out.push_back(std::move(d));
  }
  return out;
}

Expected<FrameHeader, FrameWireError> decode_header(std::span<const std::uint8_t> b) {
  if (b.size() < kHeaderLen) return unexpected(FrameWireError::Truncated);
  if (!std::equal(kMagic.begin(), kMagic.end(), b.begin()))
    return unexpected(FrameWireError::BadMagic);
  if (b[4] != kVersion) return unexpected(FrameWireError::BadVersion);
  if (b[5] != kFormatGray8) return unexpected(FrameWireError::BadFormat);
  FrameHeader h;
  h.chunk = static_cast<std::uint16_t>(le::get(b, 6, 2));
  h.chunks = static_cast<std::uint16_t>(le::get(b, 8, 2));
  h.width = static_cast<std::uint16_t>(le::get(b, 10, 2));
  h.height = static_cast<std::uint16_t>(le::get(b, 12, 2));
  const auto reserved = le::get(b, 14, 2);
  h.frame_seq = static_cast<std::uint32_t>(le::get(b, 16, 4));
  h.t_capture_us = static_cast<micros_t>(le::get(b, 20, 8));
  if (h.width == 0 || h.height == 0 || h.width > kMaxWidth || h.height > kMaxHeight ||
      reserved != 0)
    return unexpected(FrameWireError::BadGeometry);
  if (h.chunks != chunk_count(h.width, h.height) || h.chunk >= h.chunks)
    return unexpected(FrameWireError::BadChunk);
  const std::size_t n = static_cast<std::size_t>(h.width) * h.height;
  if (b.size() - kHeaderLen != payload_len(n, h.chunk)) return unexpected(FrameWireError::BadChunk);
  return h;
}

Expected<FrameAssembler::Pushed, FrameWireError> FrameAssembler::fail(FrameWireError e) {
  ++stats_.errors[static_cast<std::size_t>(e)];
  return unexpected(e);
}

Expected<FrameAssembler::Pushed, FrameWireError> FrameAssembler::push(
    std::span<const std::uint8_t> datagram) {
  ++stats_.datagrams;
  auto h = decode_header(datagram);
  if (!h) return fail(h.error());
  if (any_frame_ && h->frame_seq == cur_.frame_seq) {
    if (!in_progress_) return fail(FrameWireError::Stale);
    if (h->width != cur_.width || h->height != cur_.height || h->t_capture_us != cur_.t_capture_us)
      return fail(FrameWireError::Inconsistent);
    if (have_[h->chunk]) return fail(FrameWireError::Duplicate);
  } else if (any_frame_ && !newer(h->frame_seq, cur_.frame_seq)) {
    return fail(FrameWireError::Stale);
  } else {
    // A new frame: the one in progress (if any) is abandoned.
    if (in_progress_) ++stats_.frames_dropped;
    cur_ = *h;
    any_frame_ = in_progress_ = true;
    received_ = 0;
    image_.resize(static_cast<std::size_t>(h->width) * h->height);
    have_.assign(h->chunks, false);
  }
  const std::size_t off = static_cast<std::size_t>(h->chunk) * kChunkPayload;
  std::memcpy(image_.data() + off, datagram.data() + kHeaderLen, datagram.size() - kHeaderLen);
  have_[h->chunk] = true;
  if (++received_ < cur_.chunks) return Pushed{};
  in_progress_ = false;
  ++stats_.frames_complete;
  Pushed p;
  p.has_frame = true;
  p.frame = {image_.data(), cur_.width, cur_.height, cur_.width, cur_.frame_seq, cur_.t_capture_us};
  return p;
}

}  // namespace airdock::io::frames
