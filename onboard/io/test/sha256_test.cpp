// SPDX-License-Identifier: MIT
// SHA-256 against the FIPS 180-4 examples (NIST "SHA256.pdf" example values: "abc", the
// 448-bit two-block message, one million 'a') and the empty message.
#include "airdock/io/sha256.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {
using airdock::io::Sha256;

std::string hex(const Sha256::Digest& d) {
  static const char* k = "0123456789abcdef";
  std::string s;
  for (auto b : d) {
    s += k[b >> 4];
    s += k[b & 15];
  }
  return s;
}
std::span<const std::uint8_t> bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

TEST(Sha256, FipsVectors) {
  EXPECT_EQ(hex(Sha256::of(bytes(""))),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(hex(Sha256::of(bytes("abc"))),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(hex(Sha256::of(bytes("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"))),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  Sha256 h;
  const std::string a(1000, 'a');
  for (int i = 0; i < 1000; ++i) h.update(bytes(a));
  EXPECT_EQ(hex(h.final()), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, IncrementalEqualsOneShotAtEveryCut) {
  const std::string m = "The quick brown fox jumps over the lazy dog, then again and again...";
  const auto want = Sha256::of(bytes(m));
  EXPECT_EQ(hex(Sha256::of(bytes("The quick brown fox jumps over the lazy dog"))),
            "d7a8fbb307d7809469ca9abcb0082e4f8d5651e46d3cdb762d02d0bf37c9e592");
  for (std::size_t cut = 0; cut <= m.size(); ++cut) {
    Sha256 h;
    h.update(bytes(m.substr(0, cut)));
    h.update(bytes(m.substr(cut)));
    EXPECT_EQ(h.final(), want) << cut;
  }
  Sha256 r;
  r.update(bytes("garbage"));
  r.reset();
  r.update(bytes(m));
  EXPECT_EQ(r.final(), want);
}

}  // namespace
