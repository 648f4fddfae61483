// SPDX-License-Identifier: MIT
// MAVLink 2 framing (and MAVLink 1 reception) written from the public protocol description
// (mavlink.io "Serialization" and "Packet format"): one frame is
//   STX 0xFD | len | incompat | compat | seq | sysid | compid | msgid (3 B, LE) | payload | CRC (2
//   B)
//   [| signature 13 B when incompat bit 0 is set]
// MAVLink 1: STX 0xFE | len | seq | sysid | compid | msgid (1 B) | payload | CRC.
// The CRC is CRC-16/MCRF4XX (X.25 accumulate, init 0xFFFF, no final xor) over every byte after STX
// up to the end of the payload, then over the message's CRC_EXTRA byte (a hash of its definition).
// MAVLink 2 senders drop trailing zero bytes of the payload; receivers zero-fill to the message's
// full length, which is what `Frame::payload` holds.
//
// Contract: decode_frame() and FrameParser accept any bytes (untrusted input), never read outside
// the given span, never allocate per byte, and return one specific FrameError per rejected frame.
// Signed frames are accepted and flagged (`signed_frame`); the signature is NOT verified (no key
// management on this link) — this is stated so nobody mistakes it for authentication.
// Unknown message ids are rejected with UnknownMessage: without CRC_EXTRA the CRC cannot be
// checked. Threading: a FrameParser is used by one thread. Cost: O(bytes), a 280-byte copy per
// frame.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <vector>

#include "airdock/expected.hpp"

namespace airdock::io::mavlink {

constexpr std::uint8_t kStxV2 = 0xFD;
constexpr std::uint8_t kStxV1 = 0xFE;
constexpr std::size_t kHeaderLenV2 = 10;  // STX..msgid
constexpr std::size_t kHeaderLenV1 = 6;
constexpr std::size_t kChecksumLen = 2;
constexpr std::size_t kSignatureLen = 13;
constexpr std::size_t kMaxPayloadLen = 255;
constexpr std::size_t kMaxFrameLen = kHeaderLenV2 + kMaxPayloadLen + kChecksumLen + kSignatureLen;
constexpr std::uint8_t kIncompatSigned = 0x01;  // MAVLINK_IFLAG_SIGNED, the only defined flag

// CRC-16/MCRF4XX, the MAVLink "X.25" checksum (mavlink.io, checksum.h).
constexpr std::uint16_t crc_accumulate(std::uint8_t byte, std::uint16_t crc) {
  std::uint8_t tmp = static_cast<std::uint8_t>(byte ^ static_cast<std::uint8_t>(crc & 0xFF));
  tmp = static_cast<std::uint8_t>(tmp ^ static_cast<std::uint8_t>(tmp << 4));
  return static_cast<std::uint16_t>((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4));
}
constexpr std::uint16_t kCrcInit = 0xFFFF;
std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc = kCrcInit);

// What we know about one message id: its CRC_EXTRA and its payload length without the MAVLink 2
// extension fields (min_len, the MAVLink 1 length) and with them (max_len).
struct MessageInfo {
  std::uint32_t msgid;
  const char* name;
  std::uint8_t crc_extra;
  std::uint8_t min_len;
  std::uint8_t max_len;
};
// The messages this link speaks (see mavlink_messages.hpp); nullptr for any other id.
const MessageInfo* find_message(std::uint32_t msgid);
std::span<const MessageInfo> known_messages();

enum class FrameError : std::uint8_t {
  Truncated,                 // fewer bytes than the header's length field announces
  BadStartByte,              // first byte is neither 0xFD nor 0xFE
  BadChecksum,               // CRC over header+payload+CRC_EXTRA does not match
  UnknownMessage,            // msgid not in known_messages(): CRC cannot be checked
  BadLength,                 // payload longer than the message's definition (or v1 length != min)
  UnsupportedIncompatFlags,  // an incompat bit other than "signed": we must not parse it
  WrongMessage,              // decode<T>() called on a frame of another msgid
  kCount
};
const char* to_string(FrameError e);

struct Frame {
  std::uint8_t version = 2;  // 1 or 2
  std::uint8_t incompat_flags = 0;
  std::uint8_t compat_flags = 0;
  std::uint8_t seq = 0;
  std::uint8_t sysid = 0;
  std::uint8_t compid = 0;
  std::uint32_t msgid = 0;
  std::uint8_t wire_len = 0;  // payload bytes on the wire (after zero truncation)
  bool signed_frame = false;
  std::size_t frame_len = 0;                           // total bytes consumed, signature included
  std::array<std::uint8_t, kMaxPayloadLen> payload{};  // zero-filled beyond wire_len
  std::uint16_t checksum = 0;                          // the CRC as on the wire (checked)
  // Signed frames: link id (1), timestamp (6, 10 us units since 2015-01-01), signature (6), as
  // on the wire; verified by mavlink_signing.hpp's Verifier, not here.
  std::array<std::uint8_t, kSignatureLen> signature{};
};

// Decodes the one frame that starts at bytes[0]. Extra bytes after it are ignored.
Expected<Frame, FrameError> decode_frame(std::span<const std::uint8_t> bytes);

struct FrameHeader {
  std::uint8_t seq = 0;
  std::uint8_t sysid = 1;
  std::uint8_t compid = 1;
  bool signed_frame = false;  // sets the "signed" incompat flag; the caller appends the signature
};
// Encodes a MAVLink 2 frame of `msgid` whose full (untruncated) payload is `payload`; trailing
// zeros are truncated (first byte always kept). A signed_frame header sets the incompat flag
// (covered by the CRC) and needs kSignatureLen more bytes in `out`, which the Signer fills
// (the returned length excludes them). Returns the frame length, 0 when msgid is unknown,
// the payload is longer than the definition, or `out` is too small.
std::size_t encode_frame(const FrameHeader& h, std::uint32_t msgid,
                         std::span<const std::uint8_t> payload, std::span<std::uint8_t> out);

// Counters of one stream (reported on the operator link and in logs).
struct LinkStats {
  std::uint64_t frames_ok = 0;
  std::uint64_t garbage_bytes = 0;  // bytes skipped while searching for a start byte
  std::uint64_t lost_frames = 0;    // sequence gaps, summed over all (sysid, compid) sources
  std::array<std::uint64_t, static_cast<std::size_t>(FrameError::kCount)> errors{};
  std::uint64_t error_count(FrameError e) const { return errors[static_cast<std::size_t>(e)]; }
};

// Stream parser: feed() bytes as they arrive, then call next() until it returns nullopt.
// After a bad frame it resynchronises one byte after the bad start byte, except after an
// UnknownMessage frame (a valid frame we do not speak), which it skips whole, as the reference
// implementation does. Buffer use is bounded by what was fed but not yet consumed.
class FrameParser {
 public:
  explicit FrameParser(bool accept_v1 = true) : accept_v1_(accept_v1) {}
  void feed(std::span<const std::uint8_t> bytes);
  // nullopt: need more bytes. Otherwise one frame or one specific error (also counted in stats()).
  std::optional<Expected<Frame, FrameError>> next();
  const LinkStats& stats() const { return stats_; }

 private:
  void note_sequence(const Frame& f);
  void compact();
  bool accept_v1_;
  std::vector<std::uint8_t> buf_;
  std::size_t pos_ = 0;
  LinkStats stats_;
  std::map<std::uint16_t, std::uint8_t> last_seq_;  // key sysid<<8|compid
};

}  // namespace airdock::io::mavlink
