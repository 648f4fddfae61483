// SPDX-License-Identifier: MIT
// MAVLink 2 signing: our signed frames verify, and each refused class (unsigned, another key,
// replayed, stale new stream) gets its own verdict and counter. node-mavlink checks the same
// bytes independently (onboard/io/interop, io_interop_mavlink_signing).
#include "airdock/io/mavlink_signing.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdio>
#include <fstream>

#include "airdock/io/autopilot.hpp"
#include "airdock/io/mavlink_messages.hpp"

namespace {
using namespace airdock::io::mavlink;

SigningKey key_of(std::uint8_t seed) {
  SigningKey k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(seed + 7 * i);
  return k;
}

Frame parse(std::span<const std::uint8_t> b) {
  auto f = decode_frame(b);
  EXPECT_TRUE(f.has_value());
  return f.value_or(Frame{});
}

std::vector<std::uint8_t> start_command(Sender& tx) {
  CommandLong c;
  c.target_system = 1;
  c.target_component = 191;
  c.command = airdock::io::autopilot::kCmdMissionStart;
  std::array<std::uint8_t, kMaxFrameLen> buf{};
  const std::size_t n = tx.encode(c, buf);
  return {buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n)};
}

TEST(MavlinkSigning, TimestampIsTenMicrosecondsSince2015) {
  EXPECT_EQ(signing_timestamp(kSigningEpochUnixUs + 10), 1U);
  EXPECT_EQ(signing_timestamp(kSigningEpochUnixUs + 1'000'000), 100'000U);
  EXPECT_EQ(signing_timestamp(0), 0U);  // no clock: 0, the Signer then counts up from 1
  // 2026-01-01 00:00:00 UTC = 1767225600 s.
  EXPECT_EQ(signing_timestamp(1'767'225'600LL * 1'000'000),
            (1'767'225'600ULL - 1'420'070'400ULL) * 100'000);
}

TEST(MavlinkSigning, SignedFramesVerifyAndEachRefusalIsCounted) {
  const SigningKey key = key_of(3);
  Signer signer(key, 2);
  signer.set_time(1'000'000'000);
  Sender gcs(255, 190);
  gcs.set_signer(&signer);
  Verifier v(key);
  v.set_time(1'000'000'000);

  const auto a = start_command(gcs);
  // 7 zero params, then command, targets; the zero confirmation truncated: 32 payload bytes.
  ASSERT_EQ(a.size(), kHeaderLenV2 + 32 + kChecksumLen + kSignatureLen);
  const Frame fa = parse(a);
  EXPECT_TRUE(fa.signed_frame);
  EXPECT_EQ(fa.signature[0], 2);  // link id
  EXPECT_EQ(v.check(fa), Verdict::Accepted);
  // The same frame again: its timestamp is not newer than the stream's.
  EXPECT_EQ(v.check(fa), Verdict::Replayed);
  // The next frame within the same 10 us gets timestamp + 1 and is accepted.
  const Frame fb = parse(start_command(gcs));
  EXPECT_EQ(signer.last_timestamp(), 1'000'000'001U);
  EXPECT_EQ(v.check(fb), Verdict::Accepted);

  // Unsigned.
  Sender plain(255, 190);
  EXPECT_EQ(v.check(parse(start_command(plain))), Verdict::Unsigned);
  // Another key.
  Signer other(key_of(9), 2);
  other.set_time(1'000'000'100);
  Sender spoof(255, 190);
  spoof.set_signer(&other);
  EXPECT_EQ(v.check(parse(start_command(spoof))), Verdict::BadSignature);
  // The right key, but the signature bytes altered (CRC does not cover them).
  auto c = start_command(gcs);
  c.back() ^= 0x01;
  EXPECT_EQ(v.check(parse(c)), Verdict::BadSignature);
  // A new stream (other link id) whose timestamp is more than a minute older than ours.
  Signer old(key, 7);
  old.set_time(1'000'000'000 - kOneMinuteTs - 10);
  Sender late(255, 190);
  late.set_signer(&old);
  EXPECT_EQ(v.check(parse(start_command(late))), Verdict::Stale);
  // ... within the minute it is accepted.
  Signer recent(key, 8);
  recent.set_time(1'000'000'000 - kOneMinuteTs + 10);
  Sender ok(255, 190);
  ok.set_signer(&recent);
  EXPECT_EQ(v.check(parse(start_command(ok))), Verdict::Accepted);

  EXPECT_EQ(v.count(Verdict::Accepted), 3U);
  EXPECT_EQ(v.count(Verdict::Replayed), 1U);
  EXPECT_EQ(v.count(Verdict::Unsigned), 1U);
  EXPECT_EQ(v.count(Verdict::BadSignature), 2U);
  EXPECT_EQ(v.count(Verdict::Stale), 1U);
  EXPECT_EQ(v.refused(), 5U);
}

TEST(MavlinkSigning, AlteredPayloadUnderAValidCrcFailsTheSignature) {
  const SigningKey key = key_of(5);
  Signer s(key, 1);
  Sender tx(1, 1);
  tx.set_signer(&s);
  Verifier v(key);
  auto b = start_command(tx);
  Frame f = parse(b);
  f.payload[0] ^= 0x40;  // as if the CRC had been recomputed by an attacker without the key
  EXPECT_EQ(v.check(f), Verdict::BadSignature);
  f.payload[0] ^= 0x40;
  EXPECT_EQ(v.check(f), Verdict::Accepted);
}

TEST(MavlinkSigning, KeyFileFormatsAndPermissions) {
  const std::string dir = ::testing::TempDir();
  const std::string hex = "000102030405060708090a0b0c0d0e0f101112131415161718191A1B1C1D1E1F";
  auto write = [&](const std::string& name, const std::string& text, mode_t mode) {
    const std::string p = dir + "/" + name;
    std::remove(p.c_str());
    std::ofstream(p, std::ios::binary) << text;
    chmod(p.c_str(), mode);
    return p;
  };
  auto k = load_key_file(write("k_hex", "  " + hex + "\n", 0600));
  ASSERT_TRUE(k.has_value());
  for (std::size_t i = 0; i < 32; ++i) EXPECT_EQ((*k)[i], i);
  std::string raw(32, '\0');
  for (std::size_t i = 0; i < 32; ++i) raw[i] = static_cast<char>(0xA0 + i);
  auto r = load_key_file(write("k_raw", raw, 0400));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ((*r)[31], 0xA0 + 31);
  EXPECT_EQ(load_key_file(write("k_open", hex, 0644)).error(), KeyError::KeyPermissions);
  EXPECT_EQ(load_key_file(write("k_group", hex, 0640)).error(), KeyError::KeyPermissions);
  EXPECT_EQ(load_key_file(write("k_short", hex.substr(2), 0600)).error(), KeyError::BadFormat);
  EXPECT_EQ(load_key_file(write("k_bad", "zz" + hex.substr(2), 0600)).error(), KeyError::BadFormat);
  EXPECT_EQ(load_key_file(dir + "/no_such_key").error(), KeyError::OpenFailed);
}

}  // namespace
