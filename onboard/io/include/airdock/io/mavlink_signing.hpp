// SPDX-License-Identifier: MIT
// MAVLink 2 message signing (mavlink.io/en/guide/message_signing.html):
//   signature block = link id (u8) | timestamp (u48 LE, 10 us units since 2015-01-01 00:00:00
//   GMT) | signature (first 48 bits of SHA-256(secret_key (32) + header (10 bytes, STX included)
//   + payload (as on the wire, truncated) + CRC (2) + link id + timestamp)), after the CRC, with
//   incompat flag 0x01 set (covered by the CRC).
// Signer: signs our frames with a strictly increasing timestamp (at least the last one + 1, so
//   two frames within 10 us still differ). Verifier: the receiving rules -
//   * a frame without a signature is Unsigned (the caller refuses commands when signing is on);
//   * a wrong signature (other key, altered bytes) is BadSignature;
//   * per stream (sysid, compid, link id) the timestamp must increase: else Replayed;
//   * a stream not seen before must not be more than 1 minute older than our own timestamp
//     (the local clock, or the newest accepted timestamp if later): else Stale.
//   Accepted frames advance the stream and our timestamp. Each verdict is counted.
// Key file: 32 bytes raw, or 64 hex digits (whitespace around ignored); the file must not be
// readable or writable by group or others (like ssh keys), or it is refused (KeyPermissions).
// Pure apart from load_key_file(); time comes in as a signing timestamp. One thread.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <string>

#include "airdock/expected.hpp"
#include "airdock/io/mavlink_frame.hpp"

namespace airdock::io::mavlink {

using SigningKey = std::array<std::uint8_t, 32>;

enum class KeyError : std::uint8_t { OpenFailed, KeyPermissions, BadFormat, kCount };
const char* to_string(KeyError e);
// 32 raw bytes or 64 hex digits.
Expected<SigningKey, KeyError> parse_key(std::span<const std::uint8_t> file_bytes);
Expected<SigningKey, KeyError> load_key_file(const std::string& path);

// 1420070400 s: 2015-01-01 00:00:00 UTC in Unix time.
constexpr std::int64_t kSigningEpochUnixUs = 1'420'070'400LL * 1'000'000;
constexpr std::uint64_t kOneMinuteTs = 6'000'000;  // 60 s in 10 us units
// Unix time (us) -> signing timestamp; 0 before 2015 (no clock).
std::uint64_t signing_timestamp(std::int64_t unix_us);

// The 6 signature bytes over frame[0..len) (header through CRC) and the link id and timestamp.
std::array<std::uint8_t, 6> signature_of(const SigningKey& key,
                                         std::span<const std::uint8_t> frame_through_crc,
                                         std::uint8_t link_id, std::uint64_t timestamp);

class Signer {
 public:
  Signer(const SigningKey& key, std::uint8_t link_id) : key_(key), link_id_(link_id) {}
  // The current time as a signing timestamp (called before encoding; may stay 0 without a clock).
  void set_time(std::uint64_t timestamp) { now_ = timestamp; }
  // out[0..len) is a frame encoded with FrameHeader::signed_frame; appends the 13-byte block,
  // returns len + 13 (0 if out is too small or the frame is not flagged signed).
  std::size_t sign(std::span<std::uint8_t> out, std::size_t len);
  std::uint64_t last_timestamp() const { return last_; }

 private:
  SigningKey key_;
  std::uint8_t link_id_;
  std::uint64_t now_ = 0, last_ = 0;
};

enum class Verdict : std::uint8_t { Accepted, Unsigned, BadSignature, Replayed, Stale, kCount };
const char* to_string(Verdict v);

class Verifier {
 public:
  explicit Verifier(const SigningKey& key) : key_(key) {}
  void set_time(std::uint64_t timestamp) { local_ = std::max(local_, timestamp); }
  Verdict check(const Frame& f);
  std::uint64_t count(Verdict v) const { return counts_[static_cast<std::size_t>(v)]; }
  std::uint64_t refused() const;
  std::uint64_t timestamp() const { return local_; }

 private:
  SigningKey key_;
  std::uint64_t local_ = 0;
  std::map<std::uint32_t, std::uint64_t> last_;  // (sysid, compid, link id) -> timestamp
  std::array<std::uint64_t, static_cast<std::size_t>(Verdict::kCount)> counts_{};
};

}  // namespace airdock::io::mavlink
