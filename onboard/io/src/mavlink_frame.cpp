// SPDX-License-Identifier: MIT
#include "airdock/io/mavlink_frame.hpp"

#include <algorithm>

#include "airdock/io/mavlink_messages.hpp"

namespace airdock::io::mavlink {

std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc) {
  for (std::uint8_t b : bytes) crc = crc_accumulate(b, crc);
  return crc;
}

namespace {
template <typename T, std::size_t N>
constexpr MessageInfo info(const char* name, const std::array<FieldDef, N>& fields) {
  // The message's wire() list covers exactly its full payload.
  static_assert(wire_len<T>() == T::kMaxLen);
  return MessageInfo{T::kId, name, crc_extra_of(name, fields),
                     static_cast<std::uint8_t>(base_len_of(fields)), T::kMaxLen};
}
// Sorted by msgid (find_message does a binary search).
constexpr std::array<MessageInfo, 15> kMessages{{
    info<Heartbeat>("HEARTBEAT", kHeartbeatFields),
    info<SystemTime>("SYSTEM_TIME", kSystemTimeFields),
    info<ScaledImu>("SCALED_IMU", kScaledImuFields),
    info<Attitude>("ATTITUDE", kAttitudeFields),
    info<AttitudeQuaternion>("ATTITUDE_QUATERNION", kAttitudeQuaternionFields),
    info<LocalPositionNed>("LOCAL_POSITION_NED", kLocalPositionNedFields),
    info<CommandLong>("COMMAND_LONG", kCommandLongFields),
    info<CommandAck>("COMMAND_ACK", kCommandAckFields),
    info<SetAttitudeTarget>("SET_ATTITUDE_TARGET", kSetAttitudeTargetFields),
    info<AttitudeTarget>("ATTITUDE_TARGET", kAttitudeTargetFields),
    info<HighresImu>("HIGHRES_IMU", kHighresImuFields),
    info<Timesync>("TIMESYNC", kTimesyncFields),
    info<DebugVect>("DEBUG_VECT", kDebugVectFields),
    info<NamedValueFloat>("NAMED_VALUE_FLOAT", kNamedValueFloatFields),
    info<Statustext>("STATUSTEXT", kStatustextFields),
}};
constexpr bool sorted_by_id() {
  for (std::size_t i = 1; i < kMessages.size(); ++i)
    if (kMessages[i].msgid <= kMessages[i - 1].msgid) return false;
  return true;
}
static_assert(sorted_by_id());

// The published CRC_EXTRA values (mavlink common.xml generated headers) must equal what the
// definitions hash to: a typo in a field table cannot survive compilation.
static_assert(kMessages[0].crc_extra == 50 && kMessages[0].min_len == 9);
static_assert(kMessages[1].crc_extra == 137 && kMessages[1].min_len == 12);
static_assert(kMessages[12].crc_extra == 49 && kMessages[12].min_len == 30);
static_assert(kMessages[13].crc_extra == 170 && kMessages[13].min_len == 18);
static_assert(kMessages[2].crc_extra == 170 && kMessages[2].min_len == 22);
static_assert(kMessages[3].crc_extra == 39 && kMessages[3].min_len == 28);
static_assert(kMessages[4].crc_extra == 246 && kMessages[4].min_len == 32);
static_assert(kMessages[5].crc_extra == 185 && kMessages[5].min_len == 28);
static_assert(kMessages[6].crc_extra == 152 && kMessages[6].min_len == 33);
static_assert(kMessages[7].crc_extra == 143 && kMessages[7].min_len == 3);
static_assert(kMessages[8].crc_extra == 49 && kMessages[8].min_len == 39);
static_assert(kMessages[9].crc_extra == 22 && kMessages[9].min_len == 37);
static_assert(kMessages[10].crc_extra == 93 && kMessages[10].min_len == 62);
static_assert(kMessages[11].crc_extra == 34 && kMessages[11].min_len == 16);
static_assert(kMessages[14].crc_extra == 83 && kMessages[14].min_len == 51);
static_assert(wire_ordered(kHeartbeatFields) && wire_ordered(kScaledImuFields) &&
              wire_ordered(kCommandLongFields) && wire_ordered(kSetAttitudeTargetFields) &&
              wire_ordered(kAttitudeTargetFields) && wire_ordered(kHighresImuFields) &&
              wire_ordered(kSystemTimeFields) && wire_ordered(kDebugVectFields) &&
              wire_ordered(kNamedValueFloatFields));
}  // namespace

std::span<const MessageInfo> known_messages() {
  return kMessages;
}

const MessageInfo* find_message(std::uint32_t msgid) {
  const auto it =
      std::lower_bound(kMessages.begin(), kMessages.end(), msgid,
                       [](const MessageInfo& m, std::uint32_t id) { return m.msgid < id; });
  return (it != kMessages.end() && it->msgid == msgid) ? &*it : nullptr;
}

const char* to_string(FrameError e) {
  switch (e) {
    case FrameError::Truncated:
      return "truncated frame";
    case FrameError::BadStartByte:
      return "bad start byte";
    case FrameError::BadChecksum:
      return "bad checksum";
    case FrameError::UnknownMessage:
      return "unknown message id";
    case FrameError::BadLength:
      return "payload length does not match the message definition";
    case FrameError::UnsupportedIncompatFlags:
      return "unsupported incompatibility flags";
    case FrameError::WrongMessage:
      return "frame carries another message";
    case FrameError::kCount:
      break;
  }
  return "?";
}

Expected<Frame, FrameError> decode_frame(std::span<const std::uint8_t> b) {
  if (b.empty()) return unexpected(FrameError::Truncated);
  Frame f;
  std::size_t header = 0;
  if (b[0] == kStxV2) {
    if (b.size() < kHeaderLenV2) return unexpected(FrameError::Truncated);
    f.version = 2;
    f.wire_len = b[1];
    f.incompat_flags = b[2];
    f.compat_flags = b[3];
    f.seq = b[4];
    f.sysid = b[5];
    f.compid = b[6];
    f.msgid = static_cast<std::uint32_t>(b[7]) | (static_cast<std::uint32_t>(b[8]) << 8) |
              (static_cast<std::uint32_t>(b[9]) << 16);
    header = kHeaderLenV2;
    // Rule of the protocol: a receiver that does not understand an incompat flag must drop the
    // frame (its layout may differ).
    if ((f.incompat_flags & ~kIncompatSigned) != 0)
      return unexpected(FrameError::UnsupportedIncompatFlags);
    f.signed_frame = (f.incompat_flags & kIncompatSigned) != 0;
  } else if (b[0] == kStxV1) {
    if (b.size() < kHeaderLenV1) return unexpected(FrameError::Truncated);
    f.version = 1;
    f.wire_len = b[1];
    f.seq = b[2];
    f.sysid = b[3];
    f.compid = b[4];
    f.msgid = b[5];
    header = kHeaderLenV1;
  } else {
    return unexpected(FrameError::BadStartByte);
  }
  f.frame_len = header + f.wire_len + kChecksumLen + (f.signed_frame ? kSignatureLen : 0);
  if (b.size() < f.frame_len) return unexpected(FrameError::Truncated);

  const MessageInfo* mi = find_message(f.msgid);
  if (mi == nullptr) return unexpected(FrameError::UnknownMessage);
  std::uint16_t crc = crc16(b.subspan(1, header - 1 + f.wire_len));
  crc = crc_accumulate(mi->crc_extra, crc);
  const std::size_t c = header + f.wire_len;
  const std::uint16_t wire_crc = static_cast<std::uint16_t>(b[c] | (b[c + 1] << 8));
  if (crc != wire_crc) return unexpected(FrameError::BadChecksum);
  f.checksum = wire_crc;
  if (f.signed_frame)
    std::copy_n(b.begin() + static_cast<std::ptrdiff_t>(c + kChecksumLen), kSignatureLen,
                f.signature.begin());
  // Length is checked after the CRC: a frame with a good CRC and a wrong length is a real peer
  // speaking another definition, worth its own error; noise mostly fails the CRC first.
  if (f.version == 2 ? f.wire_len > mi->max_len : f.wire_len != mi->min_len)
    return unexpected(FrameError::BadLength);
  std::copy_n(b.begin() + static_cast<std::ptrdiff_t>(header), f.wire_len, f.payload.begin());
  return f;
}

std::size_t encode_frame(const FrameHeader& h, std::uint32_t msgid,
                         std::span<const std::uint8_t> payload, std::span<std::uint8_t> out) {
  const MessageInfo* mi = find_message(msgid);
  if (mi == nullptr || payload.size() > mi->max_len || payload.empty()) return 0;
  std::size_t len = payload.size();
  while (len > 1 && payload[len - 1] == 0) --len;  // MAVLink 2 zero truncation; keep byte 0
  const std::size_t total = kHeaderLenV2 + len + kChecksumLen;
  if (out.size() < total + (h.signed_frame ? kSignatureLen : 0)) return 0;
  out[0] = kStxV2;
  out[1] = static_cast<std::uint8_t>(len);
  out[2] = h.signed_frame ? kIncompatSigned : 0;
  out[3] = 0;
  out[4] = h.seq;
  out[5] = h.sysid;
  out[6] = h.compid;
  out[7] = static_cast<std::uint8_t>(msgid);
  out[8] = static_cast<std::uint8_t>(msgid >> 8);
  out[9] = static_cast<std::uint8_t>(msgid >> 16);
  std::copy_n(payload.begin(), len, out.begin() + kHeaderLenV2);
  std::uint16_t crc = crc16(out.subspan(1, kHeaderLenV2 - 1 + len));
  crc = crc_accumulate(mi->crc_extra, crc);
  out[kHeaderLenV2 + len] = static_cast<std::uint8_t>(crc);
  out[kHeaderLenV2 + len + 1] = static_cast<std::uint8_t>(crc >> 8);
  return total;
}

void FrameParser::feed(std::span<const std::uint8_t> bytes) {
  compact();
  buf_.insert(buf_.end(), bytes.begin(), bytes.end());
}

void FrameParser::compact() {
  if (pos_ == 0) return;
  buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(pos_));
  pos_ = 0;
}

void FrameParser::note_sequence(const Frame& f) {
  const auto key = static_cast<std::uint16_t>((f.sysid << 8) | f.compid);
  const auto it = last_seq_.find(key);
  if (it != last_seq_.end()) {
    // Gap modulo 256: a duplicate or reordered frame counts as 255 lost, as in the reference
    // implementation; on a serial or UDP point-to-point link neither happens in practice.
    const auto gap = static_cast<std::uint8_t>(f.seq - it->second - 1);
    stats_.lost_frames += gap;
    it->second = f.seq;
  } else if (last_seq_.size() < 64) {  // bound the table against spoofed source ids
    last_seq_.emplace(key, f.seq);
  }
}

std::optional<Expected<Frame, FrameError>> FrameParser::next() {
  for (;;) {
    while (pos_ < buf_.size() && buf_[pos_] != kStxV2 && !(accept_v1_ && buf_[pos_] == kStxV1)) {
      ++pos_;
      ++stats_.garbage_bytes;
    }
    if (pos_ >= buf_.size()) return std::nullopt;
    auto r = decode_frame(std::span<const std::uint8_t>(buf_).subspan(pos_));
    if (r.has_value()) {
      pos_ += r->frame_len;
      ++stats_.frames_ok;
      note_sequence(*r);
      return r;
    }
    const FrameError e = r.error();
    if (e == FrameError::Truncated) return std::nullopt;
    if (e == FrameError::UnknownMessage) {
      // Skip the whole (plausible) frame: length fields are known even when the message is not.
      const std::size_t hdr = buf_[pos_] == kStxV2 ? kHeaderLenV2 : kHeaderLenV1;
      const bool sig = buf_[pos_] == kStxV2 && (buf_[pos_ + 2] & kIncompatSigned) != 0;
      pos_ += hdr + buf_[pos_ + 1] + kChecksumLen + (sig ? kSignatureLen : 0);
    } else {
      ++pos_;  // resynchronise on the next start byte
    }
    ++stats_.errors[static_cast<std::size_t>(e)];
    return r;
  }
}

}  // namespace airdock::io::mavlink
