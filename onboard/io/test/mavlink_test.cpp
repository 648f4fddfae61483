// SPDX-License-Identifier: MIT
// MAVLink framing and message tests: CRC check value, CRC_EXTRA/length tables, round trips of
// every message, zero truncation, each rejection with its own error, stream resync and loss count.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "airdock/io/mavlink_frame.hpp"
#include "airdock/io/mavlink_messages.hpp"

using namespace airdock::io::mavlink;

namespace {

std::vector<std::uint8_t> frame_of(const auto& msg, std::uint8_t seq = 7) {
  std::vector<std::uint8_t> out(kMaxFrameLen);
  const std::size_t n = encode(msg, FrameHeader{seq, 1, 191}, out);
  out.resize(n);
  return out;
}

template <typename T>
T round_trip(const T& msg) {
  const auto bytes = frame_of(msg);
  EXPECT_GT(bytes.size(), kHeaderLenV2 + kChecksumLen);
  auto f = decode_frame(bytes);
  EXPECT_TRUE(f.has_value()) << (f ? "" : to_string(f.error()));
  EXPECT_EQ(f->msgid, T::kId);
  EXPECT_EQ(f->frame_len, bytes.size());
  auto m = decode<T>(*f);
  EXPECT_TRUE(m.has_value());
  return *m;
}

// Re-computes the CRC after editing a frame, to build frames that pass the checksum.
void fix_crc(std::vector<std::uint8_t>& b, std::uint8_t crc_extra) {
  const std::size_t len = b[1];
  std::uint16_t crc = crc16(std::span<const std::uint8_t>(b).subspan(1, kHeaderLenV2 - 1 + len));
  crc = crc_accumulate(crc_extra, crc);
  b[kHeaderLenV2 + len] = static_cast<std::uint8_t>(crc);
  b[kHeaderLenV2 + len + 1] = static_cast<std::uint8_t>(crc >> 8);
}

}  // namespace

TEST(MavlinkCrc, CheckValueOfMcrf4xx) {
  // CRC-16/MCRF4XX catalogue check value over "123456789".
  const char* s = "123456789";
  const auto crc = crc16({reinterpret_cast<const std::uint8_t*>(s), 9});
  EXPECT_EQ(crc, 0x6F91);
}

TEST(MavlinkCrc, TableMatchesPublishedExtrasAndLengths) {
  struct Row {
    std::uint32_t id;
    std::uint8_t extra, min, max;
  };
  // Values from the MAVLink generated C headers (MAVLINK_MSG_ID_*_CRC / _MIN_LEN / _LEN).
  const Row rows[] = {{0, 50, 9, 9},     {2, 137, 12, 12},  {250, 49, 30, 30}, {251, 170, 18, 18},
                      {26, 170, 22, 24}, {30, 39, 28, 28},  {31, 246, 32, 48}, {32, 185, 28, 28},
                      {76, 152, 33, 33}, {77, 143, 3, 10},  {82, 49, 39, 51},  {83, 22, 37, 37},
                      {105, 93, 62, 63}, {111, 34, 16, 18}, {253, 83, 51, 54}};
  ASSERT_EQ(known_messages().size(), std::size(rows));
  for (const Row& r : rows) {
    const MessageInfo* mi = find_message(r.id);
    ASSERT_NE(mi, nullptr) << r.id;
    EXPECT_EQ(mi->crc_extra, r.extra) << mi->name;
    EXPECT_EQ(mi->min_len, r.min) << mi->name;
    EXPECT_EQ(mi->max_len, r.max) << mi->name;
  }
  EXPECT_EQ(find_message(1), nullptr);
  EXPECT_EQ(find_message(0xFFFFFF), nullptr);
}

TEST(MavlinkMessages, HeartbeatRoundTripAndLayout) {
  Heartbeat hb;
  hb.type = 2;
  hb.autopilot = 12;
  hb.base_mode = 0x81;
  hb.custom_mode = 6U << 16;
  hb.system_status = 4;
  const auto bytes = frame_of(hb, 42);
  // Header: STX, len 9, flags, seq, sys, comp, msgid 0.
  ASSERT_EQ(bytes.size(), 10U + 9U + 2U);
  EXPECT_EQ(bytes[0], 0xFD);
  EXPECT_EQ(bytes[1], 9);
  EXPECT_EQ(bytes[4], 42);
  EXPECT_EQ(bytes[5], 1);
  EXPECT_EQ(bytes[6], 191);
  // custom_mode first on the wire (largest type), little-endian: 00 00 06 00.
  EXPECT_EQ(bytes[10], 0x00);
  EXPECT_EQ(bytes[12], 0x06);
  EXPECT_EQ(bytes[14], 2);   // type
  EXPECT_EQ(bytes[15], 12);  // autopilot
  EXPECT_EQ(bytes[18], 3);   // mavlink_version
  const Heartbeat back = round_trip(hb);
  EXPECT_EQ(back.custom_mode, hb.custom_mode);
  EXPECT_EQ(back.base_mode, hb.base_mode);
  EXPECT_EQ(back.type, hb.type);
  EXPECT_EQ(back.autopilot, hb.autopilot);
  EXPECT_EQ(back.system_status, hb.system_status);
  EXPECT_EQ(back.mavlink_version, 3);
}

TEST(MavlinkMessages, SetAttitudeTargetRoundTripWithExtension) {
  SetAttitudeTarget s;
  s.time_boot_ms = 123456;
  s.target_system = 1;
  s.target_component = 1;
  s.type_mask = 7;
  s.q = {0.9F, 0.1F, -0.2F, 0.3F};
  s.body_roll_rate = 0.5F;
  s.body_pitch_rate = -0.25F;
  s.body_yaw_rate = 1.5F;
  s.thrust = 0.62F;
  s.thrust_body = {0.0F, 0.0F, -0.7F};
  const auto b = round_trip(s);
  EXPECT_EQ(b.time_boot_ms, s.time_boot_ms);
  EXPECT_EQ(b.q, s.q);
  EXPECT_EQ(b.body_roll_rate, s.body_roll_rate);
  EXPECT_EQ(b.body_pitch_rate, s.body_pitch_rate);
  EXPECT_EQ(b.body_yaw_rate, s.body_yaw_rate);
  EXPECT_EQ(b.thrust, s.thrust);
  EXPECT_EQ(b.type_mask, 7);
  EXPECT_EQ(b.thrust_body, s.thrust_body);
}

TEST(MavlinkMessages, ZeroTruncationKeepsFirstByteAndZeroFillsOnDecode) {
  SetAttitudeTarget s;  // thrust_body (extension) zero: truncated away, and type_mask too
  s.time_boot_ms = 1;
  s.q = {1, 0, 0, 0};
  s.thrust = 0.5F;
  const auto bytes = frame_of(s);
  EXPECT_EQ(bytes[1], 36);  // payload ends with thrust at offset 32..35
  const auto b = round_trip(s);
  EXPECT_EQ(b.thrust, 0.5F);
  EXPECT_EQ(b.type_mask, 0);
  EXPECT_EQ(b.thrust_body[2], 0.0F);

  const Heartbeat zero{0, 0, 0, 0, 0, 0};
  const auto z = frame_of(zero);
  EXPECT_EQ(z[1], 1);  // the first payload byte is never truncated
  EXPECT_EQ(round_trip(zero).custom_mode, 0U);
}

TEST(MavlinkMessages, AllOtherMessagesRoundTrip) {
  Attitude a{1000, 0.1F, -0.2F, 3.0F, 0.01F, 0.02F, -0.03F};
  const auto a2 = round_trip(a);
  EXPECT_EQ(a2.time_boot_ms, 1000U);
  EXPECT_EQ(a2.yaw, 3.0F);
  EXPECT_EQ(a2.yawspeed, -0.03F);

  AttitudeQuaternion q;
  q.time_boot_ms = 77;
  q.q1 = 0.7071F;
  q.q4 = 0.7071F;
  q.pitchspeed = 0.4F;
  q.repr_offset_q = {1, 0, 0, 0};
  const auto q2 = round_trip(q);
  EXPECT_EQ(q2.q1, q.q1);
  EXPECT_EQ(q2.q4, q.q4);
  EXPECT_EQ(q2.pitchspeed, q.pitchspeed);
  EXPECT_EQ(q2.repr_offset_q, q.repr_offset_q);

  LocalPositionNed l{5, 1.5F, -2.5F, -10.0F, 0.3F, -0.4F, 0.05F};
  const auto l2 = round_trip(l);
  EXPECT_EQ(l2.x, 1.5F);
  EXPECT_EQ(l2.z, -10.0F);
  EXPECT_EQ(l2.vz, 0.05F);

  ScaledImu si;
  si.time_boot_ms = 9;
  si.zacc = -1000;
  si.xgyro = 12;
  si.zmag = -300;
  si.temperature = 2512;
  const auto si2 = round_trip(si);
  EXPECT_EQ(si2.zacc, -1000);
  EXPECT_EQ(si2.xgyro, 12);
  EXPECT_EQ(si2.zmag, -300);
  EXPECT_EQ(si2.temperature, 2512);

  HighresImu h;
  h.time_usec = 0x0123456789ABCDEFULL;
  h.zacc = -9.81F;
  h.ygyro = 0.02F;
  h.pressure_alt = 488.0F;
  h.temperature = 31.5F;
  h.fields_updated = 0x1FFF;
  h.id = 2;
  const auto h2 = round_trip(h);
  EXPECT_EQ(h2.time_usec, h.time_usec);
  EXPECT_EQ(h2.zacc, h.zacc);
  EXPECT_EQ(h2.ygyro, h.ygyro);
  EXPECT_EQ(h2.pressure_alt, h.pressure_alt);
  EXPECT_EQ(h2.temperature, h.temperature);
  EXPECT_EQ(h2.fields_updated, h.fields_updated);
  EXPECT_EQ(h2.id, 2);

  Timesync t{-5, 1'700'000'000'000'000'000LL, 1, 1};
  const auto t2 = round_trip(t);
  EXPECT_EQ(t2.tc1, -5);
  EXPECT_EQ(t2.ts1, t.ts1);
  EXPECT_EQ(t2.target_component, 1);

  CommandLong c;
  c.target_system = 1;
  c.target_component = 1;
  c.command = 400;
  c.confirmation = 2;
  c.param = {0, 21196, 0, 0, 0, 0, -1};
  const auto c2 = round_trip(c);
  EXPECT_EQ(c2.command, 400);
  EXPECT_EQ(c2.param, c.param);
  EXPECT_EQ(c2.confirmation, 2);

  CommandAck k{176, 4, 50, -7, 255, 190};
  const auto k2 = round_trip(k);
  EXPECT_EQ(k2.command, 176);
  EXPECT_EQ(k2.result, 4);
  EXPECT_EQ(k2.progress, 50);
  EXPECT_EQ(k2.result_param2, -7);
  EXPECT_EQ(k2.target_system, 255);
  EXPECT_EQ(k2.target_component, 190);

  Statustext st = Statustext::make(4, "airdock: gate armed");
  st.id = 3;
  st.chunk_seq = 1;
  const auto st2 = round_trip(st);
  EXPECT_EQ(st2.view(), "airdock: gate armed");
  EXPECT_EQ(st2.severity, 4);
  EXPECT_EQ(st2.id, 3);
  const auto full = Statustext::make(6, std::string(80, 'x'));
  EXPECT_EQ(full.view().size(), 50U);  // exactly 50 chars: no terminator on the wire

  AttitudeTarget at;
  at.q = {0.5F, 0.5F, 0.5F, 0.5F};
  at.thrust = 0.4F;
  at.type_mask = 7;
  const auto at2 = round_trip(at);
  EXPECT_EQ(at2.q, at.q);
  EXPECT_EQ(at2.type_mask, 7);
}

TEST(MavlinkFrame, DecodeOfWrongMessageTypeIsAnError) {
  auto f = decode_frame(frame_of(Heartbeat{}));
  ASSERT_TRUE(f);
  EXPECT_EQ(decode<Attitude>(*f).error(), FrameError::WrongMessage);
}

TEST(MavlinkFrame, EveryTruncationIsRejectedAsTruncated) {
  const auto bytes = frame_of(HighresImu{1, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 7, 1});
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    auto r = decode_frame(std::span<const std::uint8_t>(bytes).first(n));
    ASSERT_FALSE(r) << n;
    EXPECT_EQ(r.error(), FrameError::Truncated) << n;
  }
  EXPECT_TRUE(decode_frame(bytes));
}

TEST(MavlinkFrame, EveryFlippedBitAfterTheLengthIsCaught) {
  const auto good = frame_of(CommandLong{1, 1, 400, 0, {1, 0, 0, 0, 0, 0, 0}});
  // Bytes 4.. (seq, ids, msgid, payload, crc): a single-bit error gives BadChecksum or, for a
  // flipped msgid, UnknownMessage. (len/flags are tested separately.)
  for (std::size_t i = 4; i < good.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      auto b = good;
      b[i] = static_cast<std::uint8_t>(b[i] ^ (1 << bit));
      auto r = decode_frame(b);
      ASSERT_FALSE(r) << i << ":" << bit;
      if (i >= 7 && i <= 9 && find_message(b[7] | (b[8] << 8) | (b[9] << 16)) == nullptr)
        EXPECT_EQ(r.error(), FrameError::UnknownMessage);
      else
        EXPECT_EQ(r.error(), FrameError::BadChecksum) << i << ":" << bit;
    }
  }
}

TEST(MavlinkFrame, SpecificErrors) {
  const auto good = frame_of(Heartbeat{5, 2, 12, 1, 4, 3});
  std::vector<std::uint8_t> b = good;
  b[0] = 0x55;
  EXPECT_EQ(decode_frame(b).error(), FrameError::BadStartByte);

  b = good;
  b[2] = 0x02;  // an incompat flag we do not know
  EXPECT_EQ(decode_frame(b).error(), FrameError::UnsupportedIncompatFlags);

  b = good;
  b[7] = 1;  // SYS_STATUS: not a message we speak
  EXPECT_EQ(decode_frame(b).error(), FrameError::UnknownMessage);

  // A HEARTBEAT with a 12-byte payload and a correct CRC: a peer with another definition.
  b = good;
  b.insert(b.begin() + 19, {1, 2, 3});
  b[1] = 12;
  fix_crc(b, 50);
  EXPECT_EQ(decode_frame(b).error(), FrameError::BadLength);
}

TEST(MavlinkFrame, SignedFramesAreAcceptedAndFlagged) {
  auto b = frame_of(Heartbeat{5, 2, 12, 1, 4, 3});
  b[2] = kIncompatSigned;
  fix_crc(b, 50);  // the flags byte is covered by the CRC
  for (int i = 0; i < 13; ++i) b.push_back(static_cast<std::uint8_t>(0xA0 + i));
  auto r = decode_frame(b);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->signed_frame);
  EXPECT_EQ(r->frame_len, b.size());
  // Without its signature it is a truncated frame.
  EXPECT_EQ(decode_frame(std::span<const std::uint8_t>(b).first(b.size() - 1)).error(),
            FrameError::Truncated);
}

TEST(MavlinkFrame, MavlinkV1FramesDecode) {
  // Build a v1 HEARTBEAT by hand: FE len seq sys comp msgid payload crc.
  Payload p{};
  pack(Heartbeat{3, 2, 3, 0x51, 4, 3}, p);
  std::vector<std::uint8_t> b = {0xFE, 9, 17, 1, 1, 0};
  b.insert(b.end(), p.begin(), p.begin() + 9);
  std::uint16_t crc = crc16(std::span<const std::uint8_t>(b).subspan(1));
  crc = crc_accumulate(50, crc);
  b.push_back(static_cast<std::uint8_t>(crc));
  b.push_back(static_cast<std::uint8_t>(crc >> 8));
  auto r = decode_frame(b);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->version, 1);
  EXPECT_EQ(r->seq, 17);
  EXPECT_EQ(decode<Heartbeat>(*r)->custom_mode, 0x51U);
  FrameParser v2_only(false);
  v2_only.feed(b);
  EXPECT_FALSE(v2_only.next().has_value());
  EXPECT_EQ(v2_only.stats().garbage_bytes, b.size());
}

TEST(MavlinkParser, ByteByByteWithGarbageAndLossCounting) {
  std::vector<std::uint8_t> stream = {0x00, 0x11, 0xFD, 0x03};  // noise, a false start byte
  for (std::uint8_t seq : {0, 1, 2, 5, 6}) {                    // seq 3 and 4 lost
    auto f = frame_of(Attitude{seq, 0, 0, 0, 0, 0, 0}, seq);
    stream.insert(stream.end(), f.begin(), f.end());
    stream.push_back(0x42);
  }
  FrameParser p;
  std::vector<std::uint32_t> got;
  for (std::uint8_t byte : stream) {
    p.feed({&byte, 1});
    while (auto r = p.next()) {
      if (r->has_value()) got.push_back(decode<Attitude>(r->value())->time_boot_ms);
    }
  }
  EXPECT_EQ(got, (std::vector<std::uint32_t>{0, 1, 2, 5, 6}));
  EXPECT_EQ(p.stats().frames_ok, 5U);
  EXPECT_EQ(p.stats().lost_frames, 2U);
  EXPECT_GE(p.stats().garbage_bytes, 7U);
}

TEST(MavlinkParser, UnknownMessagesAreSkippedWhole) {
  // A valid-looking frame of msgid 1 (SYS_STATUS) whose payload contains a fake start byte.
  std::vector<std::uint8_t> s = {0xFD, 4, 0,    0,    9,    1,    1,    1,
                                 0,    0, 0xFD, 0xFD, 0xFD, 0xFD, 0x12, 0x34};
  auto hb = frame_of(Heartbeat{1, 2, 3, 4, 5, 3});
  s.insert(s.end(), hb.begin(), hb.end());
  FrameParser p;
  p.feed(s);
  auto r1 = p.next();
  ASSERT_TRUE(r1.has_value());
  EXPECT_EQ(r1->error(), FrameError::UnknownMessage);
  auto r2 = p.next();
  ASSERT_TRUE(r2.has_value() && r2->has_value());
  EXPECT_EQ(r2->value().msgid, 0U);
  EXPECT_FALSE(p.next().has_value());
  EXPECT_EQ(p.stats().error_count(FrameError::UnknownMessage), 1U);
  EXPECT_EQ(p.stats().error_count(FrameError::BadChecksum), 0U);
}

TEST(MavlinkParser, RandomNoiseNeverHidesRealFrames) {
  std::mt19937 rng(1234);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<std::uint8_t> s;
  int sent = 0;
  for (int k = 0; k < 300; ++k) {
    const int noise = byte(rng) % 40;
    for (int i = 0; i < noise; ++i) {
      // No start bytes in the noise: a noise 0xFD could announce a length that swallows the
      // next real frame, which is inherent to the protocol (the next frames would still sync).
      std::uint8_t v = static_cast<std::uint8_t>(byte(rng));
      if (v == kStxV2 || v == kStxV1) v = 0;
      s.push_back(v);
    }
    auto f = frame_of(LocalPositionNed{static_cast<std::uint32_t>(k), 1, 2, 3, 4, 5, 6},
                      static_cast<std::uint8_t>(k));
    s.insert(s.end(), f.begin(), f.end());
    ++sent;
  }
  FrameParser p;
  int got = 0;
  for (std::size_t i = 0; i < s.size(); i += 97) {
    p.feed(std::span<const std::uint8_t>(s).subspan(i, std::min<std::size_t>(97, s.size() - i)));
    while (auto r = p.next())
      if (r->has_value()) ++got;
  }
  EXPECT_EQ(got, sent);
  EXPECT_EQ(p.stats().lost_frames, 0U);

  // And pure noise with start bytes: no crash, every byte accounted for.
  FrameParser q;
  std::vector<std::uint8_t> junk(20000);
  for (auto& v : junk) v = static_cast<std::uint8_t>(byte(rng));
  q.feed(junk);
  std::uint64_t events = 0;
  while (q.next()) ++events;
  EXPECT_GT(events, 0U);
}

TEST(MavlinkSender, SequenceWraps) {
  Sender s(1, 191);
  std::array<std::uint8_t, kMaxFrameLen> buf{};
  std::uint8_t last = 0;
  for (int i = 0; i < 300; ++i) {
    ASSERT_GT(s.encode(Heartbeat{}, buf), 0U);
    last = buf[4];
  }
  EXPECT_EQ(last, static_cast<std::uint8_t>(299));
  std::array<std::uint8_t, 5> tiny{};
  EXPECT_EQ(s.encode(Heartbeat{}, tiny), 0U);
}
