// SPDX-License-Identifier: MIT
#include "airdock/io/mavlink_signing.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "airdock/io/mavlink_messages.hpp"
#include "airdock/io/sha256.hpp"
#include "airdock/le_bytes.hpp"

namespace airdock::io::mavlink {

const char* to_string(KeyError e) {
  switch (e) {
    case KeyError::OpenFailed:
      return "cannot read the signing key file";
    case KeyError::KeyPermissions:
      return "signing key file is accessible by group or others (chmod 600 it)";
    case KeyError::BadFormat:
      return "signing key file holds neither 32 bytes nor 64 hex digits";
    case KeyError::kCount:
      break;
  }
  return "?";
}

namespace {
int hex_digit(std::uint8_t c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
bool space(std::uint8_t c) {
  return c == ' ' || c == '\n' || c == '\r' || c == '\t';
}
}  // namespace

Expected<SigningKey, KeyError> parse_key(std::span<const std::uint8_t> b) {
  SigningKey k{};
  if (b.size() == k.size()) {
    std::copy(b.begin(), b.end(), k.begin());
    return k;
  }
  std::size_t from = 0, to = b.size();
  while (from < to && space(b[from])) ++from;
  while (to > from && space(b[to - 1])) --to;
  if (to - from != 2 * k.size()) return unexpected(KeyError::BadFormat);
  for (std::size_t i = 0; i < k.size(); ++i) {
    const int hi = hex_digit(b[from + 2 * i]), lo = hex_digit(b[from + 2 * i + 1]);
    if (hi < 0 || lo < 0) return unexpected(KeyError::BadFormat);
    k[i] = static_cast<std::uint8_t>(hi << 4 | lo);
  }
  return k;
}

Expected<SigningKey, KeyError> load_key_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return unexpected(KeyError::OpenFailed);
  struct stat st {};
  if (fstat(fileno(f), &st) != 0) {
    std::fclose(f);
    return unexpected(KeyError::OpenFailed);
  }
  if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    std::fclose(f);
    return unexpected(KeyError::KeyPermissions);
  }
  std::vector<std::uint8_t> b(200);
  const std::size_t n = std::fread(b.data(), 1, b.size(), f);
  std::fclose(f);
  b.resize(n);
  return parse_key(b);
}

std::uint64_t signing_timestamp(std::int64_t unix_us) {
  if (unix_us <= kSigningEpochUnixUs) return 0;
  return static_cast<std::uint64_t>(unix_us - kSigningEpochUnixUs) / 10;
}

std::array<std::uint8_t, 6> signature_of(const SigningKey& key,
                                         std::span<const std::uint8_t> frame_through_crc,
                                         std::uint8_t link_id, std::uint64_t timestamp) {
  Sha256 h;
  h.update(key);
  h.update(frame_through_crc);
  std::array<std::uint8_t, 7> lt{};
  lt[0] = link_id;
  le::put(std::span<std::uint8_t>(lt), 1, timestamp, 6);
  h.update(lt);
  const auto d = h.final();
  std::array<std::uint8_t, 6> s{};
  std::copy_n(d.begin(), 6, s.begin());
  return s;
}

std::size_t Signer::sign(std::span<std::uint8_t> out, std::size_t len) {
  if (len < kHeaderLenV2 + kChecksumLen || out.size() < len + kSignatureLen || out[0] != kStxV2 ||
      (out[2] & kIncompatSigned) == 0)
    return 0;
  last_ = std::max(now_, last_ + 1);  // strictly increasing, even within one 10 us tick
  out[len] = link_id_;
  le::put(out, len + 1, last_, 6);
  const auto s = signature_of(key_, out.first(len), link_id_, last_);
  std::copy(s.begin(), s.end(), out.begin() + static_cast<std::ptrdiff_t>(len + 7));
  return len + kSignatureLen;
}

std::size_t append_signature(Signer& s, std::span<std::uint8_t> out, std::size_t len) {
  return s.sign(out, len);
}

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::Accepted:
      return "accepted";
    case Verdict::Unsigned:
      return "unsigned";
    case Verdict::BadSignature:
      return "bad signature";
    case Verdict::Replayed:
      return "replayed (timestamp not newer than the stream's last)";
    case Verdict::Stale:
      return "stale (new stream more than 1 minute old)";
    case Verdict::kCount:
      break;
  }
  return "?";
}

std::uint64_t Verifier::refused() const {
  std::uint64_t n = 0;
  for (std::size_t i = 1; i < counts_.size(); ++i) n += counts_[i];
  return n;
}

Verdict Verifier::check(const Frame& f) {
  auto verdict = [&](Verdict v) {
    ++counts_[static_cast<std::size_t>(v)];
    return v;
  };
  if (!f.signed_frame || f.version != 2) return verdict(Verdict::Unsigned);
  // The frame's bytes through the CRC, as they were on the wire.
  std::array<std::uint8_t, kHeaderLenV2 + kMaxPayloadLen + kChecksumLen> wire{};
  wire[0] = kStxV2;
  wire[1] = f.wire_len;
  wire[2] = f.incompat_flags;
  wire[3] = f.compat_flags;
  wire[4] = f.seq;
  wire[5] = f.sysid;
  wire[6] = f.compid;
  le::put(std::span<std::uint8_t>(wire), 7, f.msgid, 3);
  std::copy_n(f.payload.begin(), f.wire_len, wire.begin() + kHeaderLenV2);
  le::put(std::span<std::uint8_t>(wire), kHeaderLenV2 + f.wire_len, f.checksum, 2);
  const std::uint8_t link_id = f.signature[0];
  const std::uint64_t ts = le::get(f.signature, 1, 6);
  const auto want = signature_of(
      key_, std::span<const std::uint8_t>(wire).first(kHeaderLenV2 + f.wire_len + kChecksumLen),
      link_id, ts);
  if (!std::equal(want.begin(), want.end(), f.signature.begin() + 7))
    return verdict(Verdict::BadSignature);
  const std::uint32_t stream = static_cast<std::uint32_t>(f.sysid) << 16 |
                               static_cast<std::uint32_t>(f.compid) << 8 | link_id;
  const auto it = last_.find(stream);
  if (it != last_.end()) {
    if (ts <= it->second) return verdict(Verdict::Replayed);
    it->second = ts;
  } else {
    if (ts + kOneMinuteTs < local_) return verdict(Verdict::Stale);
    if (last_.size() < 64) last_.emplace(stream, ts);  // bounded against spoofed ids
  }
  local_ = std::max(local_, ts);
  return verdict(Verdict::Accepted);
}

}  // namespace airdock::io::mavlink
