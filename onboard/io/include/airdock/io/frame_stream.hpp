// SPDX-License-Identifier: MIT
// Camera frames over UDP: one 8-bit grayscale image cut into datagrams, and put back together.
// Used where the camera is not on the companion's own bus: the SIL simulator (dock_bench serve)
// renders the bench camera's images and streams them to dock_onboard (camera.source
// frames:udp:...), which runs the same AprilTag detector on them as on V4L2 frames. A network
// camera on the vehicle could send the same stream.
// Wire (little-endian), every datagram = a 28-byte header + payload:
//   "ADFR" | version u8 (1) | format u8 (1 = GRAY8) | chunk u16 | chunks u16 | width u16 |
//   height u16 | reserved u16 (0) | frame_seq u32 | t_capture_us i64 (the sender's clock, which
//   must be the companion's: CLOCK_MONOTONIC live, the simulated clock in lock-step)
//   payload: bytes [chunk * kChunkPayload, min((chunk + 1) * kChunkPayload, width * height)) of
//   the image, rows top to bottom, no padding (stride = width).
//   chunks = ceil(width * height / kChunkPayload); a 640 x 480 frame is 6 datagrams (307 kB).
// Contract: FrameAssembler::push() accepts any bytes, never reads outside the span and returns
//   one specific FrameWireError for a datagram it cannot use; the frame being assembled is kept
//   (a stray datagram does not destroy it). A datagram of a newer frame_seq abandons the
//   incomplete one (counted as dropped); one of an older frame is rejected as Stale. Wrap-around
//   of frame_seq is handled (serial-number arithmetic). At most kMaxWidth x kMaxHeight pixels;
//   the one frame buffer is allocated on the first frame and reused.
// Threading: a FrameAssembler is used by one thread.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "airdock/expected.hpp"
#include "airdock/time.hpp"

namespace airdock::io::frames {

constexpr std::size_t kHeaderLen = 28;
// 60 000 image bytes per datagram: under the IPv4 UDP maximum (65 507) with room to spare.
constexpr std::size_t kChunkPayload = 60'000;
constexpr std::size_t kMaxDatagram = kHeaderLen + kChunkPayload;
constexpr std::uint16_t kMaxWidth = 4096, kMaxHeight = 3072;
constexpr std::uint8_t kVersion = 1;
constexpr std::uint8_t kFormatGray8 = 1;

enum class FrameWireError : std::uint8_t {
  Truncated,     // shorter than the header
  BadMagic,      // not "ADFR"
  BadVersion,    // version byte we do not know
  BadFormat,     // pixel format other than GRAY8
  BadGeometry,   // zero or too large width/height, or reserved bytes set
  BadChunk,      // chunk count does not match the size, chunk index out of range, or the
                 // payload length differs from what the chunk index implies
  Inconsistent,  // same frame_seq as the frame in progress but a different size or time
  Duplicate,     // a chunk already received for the frame in progress
  Stale,         // a chunk of the last frame started or an older one when that frame is no
                 // longer in progress (completed or abandoned): a late or repeated datagram
  kCount
};
const char* to_string(FrameWireError e);

struct FrameHeader {
  std::uint16_t chunk = 0, chunks = 0, width = 0, height = 0;
  std::uint32_t frame_seq = 0;
  micros_t t_capture_us = 0;
};

// The datagrams of one frame (image: width * height bytes, rows without padding).
std::vector<std::vector<std::uint8_t>> encode_frame(std::span<const std::uint8_t> image,
                                                    std::uint16_t width, std::uint16_t height,
                                                    std::uint32_t frame_seq, micros_t t_capture_us);
// Datagrams a frame of this size needs.
std::size_t chunk_count(std::uint16_t width, std::uint16_t height);
// Parses and checks one datagram's header (geometry, chunk index, payload length).
Expected<FrameHeader, FrameWireError> decode_header(std::span<const std::uint8_t> datagram);

// A complete frame, valid until the next push().
struct FrameView {
  const std::uint8_t* data = nullptr;
  int width = 0, height = 0, stride = 0;
  std::uint32_t frame_seq = 0;
  micros_t t_capture_us = 0;
};

struct FrameStats {
  std::uint64_t datagrams = 0, frames_complete = 0, frames_dropped = 0;
  std::array<std::uint64_t, static_cast<std::size_t>(FrameWireError::kCount)> errors{};
  std::uint64_t error_count(FrameWireError e) const { return errors[static_cast<std::size_t>(e)]; }
};

class FrameAssembler {
 public:
  // has_frame: this datagram completed the frame (returned in frame); false: the frame is still
  // incomplete. An error leaves the frame in progress as it was.
  struct Pushed {
    bool has_frame = false;
    FrameView frame;
  };
  Expected<Pushed, FrameWireError> push(std::span<const std::uint8_t> datagram);
  const FrameStats& stats() const { return stats_; }

 private:
  Expected<Pushed, FrameWireError> fail(FrameWireError e);
  std::vector<std::uint8_t> image_;
  std::vector<bool> have_;  // per chunk of the frame in progress
  FrameHeader cur_{};
  bool in_progress_ = false, any_frame_ = false;
  std::size_t received_ = 0;
  FrameStats stats_;
};

}  // namespace airdock::io::frames
