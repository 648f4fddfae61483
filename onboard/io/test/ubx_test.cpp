// SPDX-License-Identifier: MIT
// UBX: checksum on published frames, NAV-PVT parsed exactly from hand-placed bytes, encoders
// round-trip, every truncation / checksum / length / version error has its own code, stream
// parser resync among NMEA and noise, SI conversion and high-precision refinement.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "airdock/io/ubx.hpp"

using namespace airdock::io::ubx;

TEST(UbxChecksum, PublishedFrames) {
  // UBX-CFG-PRT poll and UBX-CFG-RATE 200 ms, as printed in u-blox application notes.
  const std::vector<std::uint8_t> prt = {0xB5, 0x62, 0x06, 0x00, 0x00, 0x00, 0x06, 0x18};
  const std::vector<std::uint8_t> rate = {0xB5, 0x62, 0x06, 0x08, 0x06, 0x00, 0xC8,
                                          0x00, 0x01, 0x00, 0x01, 0x00, 0xDE, 0x6A};
  auto f = decode_frame(prt);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->cls, 0x06);
  EXPECT_EQ(f->payload.size(), 0U);
  auto r = decode_frame(rate);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->payload, (std::vector<std::uint8_t>{0xC8, 0x00, 0x01, 0x00, 0x01, 0x00}));
  EXPECT_EQ(encode_frame(0x06, 0x08, r->payload), rate);
  // A valid frame we do not decode: the NAV decoders say UnknownMessage.
  EXPECT_EQ(decode_nav_pvt(*r).error(), UbxError::UnknownMessage);
}

TEST(UbxNavPvt, KnownFieldsFromHandPlacedBytes) {
  std::vector<std::uint8_t> p(92, 0);
  auto put32 = [&](std::size_t o, std::uint32_t v) {
    for (int i = 0; i < 4; ++i)
      p[o + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
  };
  put32(0, 345'600'000);  // iTOW: Friday 00:00
  p[4] = 0xEA;            // year 2026 = 0x07EA
  p[5] = 0x07;
  p[6] = 12;
  p[7] = 13;
  p[8] = 16;
  p[9] = 45;
  p[10] = 30;
  p[11] = 0x37;
  p[20] = 3;     // 3D
  p[21] = 0x83;  // gnssFixOK | diffSoln | carrSoln = fixed (2 << 6)
  p[23] = 28;
  put32(24, static_cast<std::uint32_t>(96'671'234));    // lon 9.6671234 deg
  put32(28, static_cast<std::uint32_t>(-407'654'321));  // lat -40.7654321 deg
  put32(32, 123'456);                                   // height 123.456 m
  put32(40, 14);                                        // hAcc 14 mm
  put32(48, static_cast<std::uint32_t>(-1500));         // velN -1.5 m/s
  put32(56, 250);                                       // velD 0.25 m/s
  p[76] = 0x7B;                                         // pDOP 1.23
  auto frame = decode_frame(encode_frame(0x01, 0x07, p));
  ASSERT_TRUE(frame);
  auto m = decode_nav_pvt(*frame);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->itow_ms, 345'600'000U);
  EXPECT_EQ(m->year, 2026);
  EXPECT_EQ(m->month, 12);
  EXPECT_EQ(m->sec, 30);
  EXPECT_EQ(m->fix_type, 3);
  EXPECT_EQ(m->carr_soln(), CarrierSolution::Fixed);
  EXPECT_TRUE(m->gnss_fix_ok());
  EXPECT_TRUE(m->diff_soln());
  EXPECT_EQ(m->num_sv, 28);
  EXPECT_EQ(m->lon_e7, 96'671'234);
  EXPECT_EQ(m->lat_e7, -407'654'321);
  EXPECT_EQ(m->height_mm, 123'456);
  EXPECT_EQ(m->vel_n_mmps, -1500);
  EXPECT_EQ(m->p_dop_e2, 123);
  const GnssFix fix = to_fix(*m);
  EXPECT_TRUE(fix.fix_ok);
  EXPECT_DOUBLE_EQ(fix.lat_rad, -40.7654321 * std::numbers::pi / 180.0);
  EXPECT_DOUBLE_EQ(fix.height_m, 123.456);
  EXPECT_DOUBLE_EQ(fix.vel_ned_mps[0], -1.5);
  EXPECT_DOUBLE_EQ(fix.vel_ned_mps[2], 0.25);
  EXPECT_DOUBLE_EQ(fix.h_acc_m, 0.014);
  EXPECT_EQ(to_string(fix.carr_soln), std::string("fixed"));

  // Encoder reproduces the same bytes.
  EXPECT_EQ(encode(*m), encode_frame(0x01, 0x07, p));
}

TEST(UbxNavPvt, EveryTruncationAndChecksumErrorHasItsOwnCode) {
  NavPvt p;
  p.itow_ms = 1000;
  p.flags = 0x41;
  const auto good = encode(p);
  for (std::size_t n = 0; n < good.size(); ++n) {
    auto r = decode_frame(std::span<const std::uint8_t>(good).first(n));
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), UbxError::Truncated) << n;
  }
  for (std::size_t i = 2; i < good.size(); ++i) {
    if (i == 4 || i == 5) continue;  // the length field: a different error (below)
    auto b = good;
    b[i] ^= 0x10;
    EXPECT_EQ(decode_frame(b).error(), UbxError::BadChecksum) << i;
  }
  auto b = good;
  b[0] = 0xB4;
  EXPECT_EQ(decode_frame(b).error(), UbxError::BadSync);
  b = good;
  b[1] = 0x63;
  EXPECT_EQ(decode_frame(b).error(), UbxError::BadSync);
  b = good;
  b[5] = 0x10;  // length 4188 > kMaxPayloadLen
  EXPECT_EQ(decode_frame(b).error(), UbxError::BadLength);
  b = good;
  b[4] = 90;  // shorter length: checksum now covers other bytes
  EXPECT_EQ(decode_frame(b).error(), UbxError::BadChecksum);
  // A NAV-PVT of the protocol-14 length (84) with a valid checksum: BadLength from the decoder.
  std::vector<std::uint8_t> short_payload(84, 0);
  auto f = decode_frame(encode_frame(0x01, 0x07, short_payload));
  ASSERT_TRUE(f);
  EXPECT_EQ(decode_nav_pvt(*f).error(), UbxError::BadLength);
}

TEST(UbxHpposllh, RoundTripRefineAndErrors) {
  NavPvt p;
  p.itow_ms = 5000;
  p.flags = 0x83;
  p.lat_e7 = 473'977'418;
  p.lon_e7 = 85'455'939;
  p.height_mm = 500'000;
  GnssFix fix = to_fix(p);
  NavHpposllh h;
  h.itow_ms = 5000;
  h.lat_e7 = 473'977'418;
  h.lon_e7 = 85'455'939;
  h.lat_hp_e9 = 37;
  h.lon_hp_e9 = -12;
  h.height_mm = 500'000;
  h.height_hp_01mm = 7;
  h.h_acc_01mm = 141;
  auto f = decode_frame(encode(h));
  ASSERT_TRUE(f);
  auto back = decode_nav_hpposllh(*f);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->lat_hp_e9, 37);
  EXPECT_EQ(back->lon_hp_e9, -12);
  EXPECT_EQ(back->height_hp_01mm, 7);
  ASSERT_TRUE(refine(fix, *back));
  EXPECT_TRUE(fix.high_precision);
  EXPECT_NEAR(fix.lat_rad * 180.0 / std::numbers::pi, 47.397741837, 1e-11);
  EXPECT_NEAR(fix.height_m, 500.0007, 1e-9);
  EXPECT_NEAR(fix.h_acc_m, 0.0141, 1e-12);
  NavHpposllh other = h;
  other.itow_ms = 5200;
  EXPECT_FALSE(refine(fix, other));
  other = h;
  other.flags = 1;  // invalidLlh
  EXPECT_FALSE(refine(fix, other));

  auto bytes = encode(h);
  bytes[6] = 1;  // version 1 does not exist
  const auto ck = checksum(std::span<const std::uint8_t>(bytes).subspan(2, 4 + 36));
  bytes[42] = ck[0];
  bytes[43] = ck[1];
  EXPECT_EQ(decode_nav_hpposllh(*decode_frame(bytes)).error(), UbxError::UnsupportedVersion);
}

TEST(UbxRelposned, Version1And0RoundTrip) {
  NavRelposned r;
  r.version = 1;
  r.itow_ms = 7777;
  r.rel_pos_n_cm = -1234;
  r.rel_pos_e_cm = 567;
  r.rel_pos_d_cm = -89;
  r.rel_pos_hp_n_01mm = -45;
  r.rel_pos_hp_e_01mm = 12;
  r.rel_pos_hp_d_01mm = 3;
  r.rel_pos_length_cm = 1370;
  r.rel_pos_heading_e5 = 15'500'000;
  r.acc_n_01mm = 140;
  r.flags = 0x07 | (2U << 3) | 0x20 | 0x100;
  const auto bytes = encode(r);
  EXPECT_EQ(bytes.size(), 64U + 8U);
  auto m = decode_nav_relposned(*decode_frame(bytes));
  ASSERT_TRUE(m);
  EXPECT_EQ(m->rel_pos_n_cm, -1234);
  EXPECT_EQ(m->rel_pos_heading_e5, 15'500'000);
  EXPECT_EQ(m->acc_n_01mm, 140U);
  EXPECT_EQ(m->carr_soln(), CarrierSolution::Fixed);
  EXPECT_TRUE(m->rel_pos_valid());
  EXPECT_TRUE(m->is_moving());
  const auto ned = m->rel_pos_ned_m();
  EXPECT_NEAR(ned[0], -12.3445, 1e-12);
  EXPECT_NEAR(ned[1], 5.6712, 1e-12);
  EXPECT_NEAR(ned[2], -0.8897, 1e-12);

  r.version = 0;
  r.flags = 0x07 | (1U << 3);
  const auto b0 = encode(r);
  EXPECT_EQ(b0.size(), 40U + 8U);
  auto m0 = decode_nav_relposned(*decode_frame(b0));
  ASSERT_TRUE(m0);
  EXPECT_EQ(m0->rel_pos_hp_n_01mm, -45);
  EXPECT_EQ(m0->carr_soln(), CarrierSolution::Float);
  EXPECT_EQ(m0->rel_pos_length_cm, 0);

  // Version 1 byte with the 40-byte layout: BadLength; version 2: UnsupportedVersion.
  std::vector<std::uint8_t> p40(40, 0);
  p40[0] = 1;
  EXPECT_EQ(decode_nav_relposned(*decode_frame(encode_frame(1, 0x3C, p40))).error(),
            UbxError::BadLength);
  p40[0] = 2;
  EXPECT_EQ(decode_nav_relposned(*decode_frame(encode_frame(1, 0x3C, p40))).error(),
            UbxError::UnsupportedVersion);
  EXPECT_EQ(decode_nav_relposned(*decode_frame(encode_frame(1, 0x3C, {}))).error(),
            UbxError::BadLength);
}

TEST(UbxParser, ResyncAmongNmeaAndNoise) {
  std::vector<std::uint8_t> s;
  const std::string nmea = "$GNGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\r\n";
  int sent = 0;
  std::mt19937 rng(5);
  for (int k = 0; k < 50; ++k) {
    s.insert(s.end(), nmea.begin(), nmea.end());
    if (k % 5 == 0) s.insert(s.end(), {0xB5, 0x62, 0x01, 0x07, 0x5C});  // a cut-off frame
    NavPvt p;
    p.itow_ms = static_cast<std::uint32_t>(k * 100);
    auto f = encode(p);
    s.insert(s.end(), f.begin(), f.end());
    ++sent;
  }
  UbxParser parser;
  int got = 0;
  std::uint32_t last_itow = 0;
  for (std::size_t i = 0; i < s.size(); i += 33) {
    parser.feed(
        std::span<const std::uint8_t>(s).subspan(i, std::min<std::size_t>(33, s.size() - i)));
    while (auto r = parser.next()) {
      if (r->has_value()) {
        auto p = decode_nav_pvt(r->value());
        ASSERT_TRUE(p);
        last_itow = p->itow_ms;
        ++got;
      }
    }
  }
  // A cut-off header reads the next sync bytes as its length (> kMaxPayloadLen): BadLength, then
  // resync one byte later, so no real frame is lost.
  EXPECT_EQ(got, sent);
  EXPECT_EQ(last_itow, 4900U);
  EXPECT_GT(parser.stats().garbage_bytes, 50U * nmea.size() - 1);

  UbxParser junk;
  std::vector<std::uint8_t> noise(20000);
  for (auto& v : noise) v = static_cast<std::uint8_t>(rng());
  junk.feed(noise);
  while (junk.next()) {
  }
  EXPECT_EQ(junk.stats().frames_ok, 0U);
}
