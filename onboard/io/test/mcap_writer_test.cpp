// SPDX-License-Identifier: MIT
// The MCAP writer's structure, read back with the spec's layouts by a minimal reader here (the
// independent check is @mcap/core, onboard/app/interop): CRC-32 check value, magic at both ends,
// the footer's offsets, chunk and message indexes pointing at their records, both CRCs.
#include "airdock/io/mcap_writer.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "airdock/le_bytes.hpp"

namespace {
using namespace airdock::io::mcap;
using Bytes = std::vector<std::uint8_t>;

std::uint64_t get(const Bytes& b, std::size_t at, int n) {
  return airdock::le::get(b, at, n);
}
std::string get_str(const Bytes& b, std::size_t& at) {
  const auto n = static_cast<std::size_t>(get(b, at, 4));
  std::string s(b.begin() + static_cast<std::ptrdiff_t>(at + 4),
                b.begin() + static_cast<std::ptrdiff_t>(at + 4 + n));
  at += 4 + n;
  return s;
}

TEST(McapCrc32, CheckValue) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}), 0xCBF43926U);
  // Continuing a CRC equals one CRC over the concatenation.
  const auto* p = reinterpret_cast<const std::uint8_t*>(s.data());
  EXPECT_EQ(crc32({p + 4, 5}, crc32({p, 4})), 0xCBF43926U);
}

// The eight-bytes-at-a-time CRC equals the plain bit-by-bit definition (reflected 0xEDB88320)
// at every length around the 8-byte steps and for a megabyte, continued or not.
std::uint32_t crc32_bitwise(const Bytes& b) {
  std::uint32_t c = 0xFFFFFFFFU;
  for (std::uint8_t x : b) {
    c ^= x;
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
  }
  return ~c;
}

TEST(McapCrc32, EqualsTheBitwiseDefinitionAtEveryLength) {
  Bytes b(1 << 20);
  std::uint32_t x = 12345;
  for (auto& v : b) {
    x = x * 1103515245U + 12345U;
    v = static_cast<std::uint8_t>(x >> 24);
  }
  for (std::size_t n = 0; n <= 40; ++n) {
    const Bytes part(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(n));
    EXPECT_EQ(crc32(part), crc32_bitwise(part)) << n << " bytes";
    // Split at every point: continuing equals one pass.
    for (std::size_t k = 0; k <= n; ++k)
      ASSERT_EQ(crc32(std::span(part).subspan(k), crc32(std::span(part).first(k))), crc32(part));
  }
  EXPECT_EQ(crc32(b), crc32_bitwise(b));
}

struct Written {
  Bytes b;
  std::uint16_t a = 0, c = 0;
};
Written write_sample(std::size_t chunk_size) {
  WriterOptions o;
  o.chunk_size = chunk_size;
  auto w = McapWriter::in_memory(o);
  const auto s = w.add_schema("test.Value", "jsonschema", R"({"type":"object"})");
  Written r;
  r.a = w.add_channel(s, "/a", "json", {{"unit", "m"}});
  r.c = w.add_channel(s, "/c", "json");
  EXPECT_TRUE(w.write_metadata("airdock.time", {{"k", "v"}}).has_value());
  for (int i = 0; i < 100; ++i) {
    const std::string j = "{\"v\":" + std::to_string(i) + "}";
    EXPECT_TRUE(w.write_message(i % 3 == 0 ? r.c : r.a, 1000U * static_cast<unsigned>(i), j));
  }
  EXPECT_EQ(w.write_message(7, 0, "x").error(), McapError::UnknownChannel);
  EXPECT_EQ(w.message_count(), 100U);
  EXPECT_TRUE(w.close().has_value());
  EXPECT_EQ(w.close().error(), McapError::Closed);
  EXPECT_EQ(w.write_message(r.a, 0, "x").error(), McapError::Closed);
  r.b = w.bytes();
  return r;
}

TEST(McapWriter, MagicFooterAndCrcs) {
  const Written w = write_sample(512);
  const Bytes& b = w.b;
  ASSERT_GT(b.size(), 60U);
  EXPECT_TRUE(std::equal(kMagic, kMagic + 8, b.begin()));
  EXPECT_TRUE(std::equal(kMagic, kMagic + 8, b.end() - 8));
  // Footer: the record before the closing magic, 1 + 8 + 20 bytes.
  const std::size_t footer = b.size() - 8 - 29;
  ASSERT_EQ(b[footer], static_cast<std::uint8_t>(Opcode::Footer));
  EXPECT_EQ(get(b, footer + 1, 8), 20U);
  const auto summary_start = static_cast<std::size_t>(get(b, footer + 9, 8));
  const auto summary_offset_start = static_cast<std::size_t>(get(b, footer + 17, 8));
  ASSERT_LT(summary_start, summary_offset_start);
  ASSERT_LT(summary_offset_start, footer);
  const auto summary_crc = static_cast<std::uint32_t>(get(b, footer + 25, 4));
  EXPECT_EQ(crc32(std::span(b).subspan(summary_start, footer + 25 - summary_start)), summary_crc);
  // DataEnd right before the summary, its CRC over everything before it.
  const std::size_t data_end = summary_start - 13;
  ASSERT_EQ(b[data_end], static_cast<std::uint8_t>(Opcode::DataEnd));
  EXPECT_EQ(crc32(std::span(b).first(data_end)), get(b, data_end + 9, 4));
}

TEST(McapWriter, IndexesPointAtTheirRecords) {
  const Written w = write_sample(512);
  const Bytes& b = w.b;
  const std::size_t footer = b.size() - 8 - 29;
  std::size_t at = static_cast<std::size_t>(get(b, footer + 9, 8));
  const auto end = static_cast<std::size_t>(get(b, footer + 17, 8));
  int chunks = 0, stats = 0, metadata = 0;
  std::uint64_t indexed_messages = 0;
  while (at < end) {
    const auto op = static_cast<Opcode>(b[at]);
    const auto len = static_cast<std::size_t>(get(b, at + 1, 8));
    const std::size_t body = at + 9;
    if (op == Opcode::ChunkIndex) {
      ++chunks;
      const auto chunk_at = static_cast<std::size_t>(get(b, body + 16, 8));
      const auto chunk_len = static_cast<std::size_t>(get(b, body + 24, 8));
      ASSERT_EQ(b[chunk_at], static_cast<std::uint8_t>(Opcode::Chunk));
      EXPECT_EQ(get(b, chunk_at + 1, 8) + 9, chunk_len);
      // The chunk's records and their CRC.
      const auto usize = static_cast<std::size_t>(get(b, chunk_at + 9 + 16, 8));
      const auto ucrc = static_cast<std::uint32_t>(get(b, chunk_at + 9 + 24, 4));
      std::size_t p = chunk_at + 9 + 28;
      EXPECT_EQ(get_str(b, p), "");
      EXPECT_EQ(get(b, p, 8), usize);
      const std::size_t records = p + 8;
      EXPECT_EQ(crc32(std::span(b).subspan(records, usize)), ucrc);
      // Message indexes: every entry names a Message record of its channel at its log time.
      const auto map_len = static_cast<std::size_t>(get(b, body + 32, 4));
      for (std::size_t e = body + 36; e < body + 36 + map_len; e += 10) {
        const auto ch = static_cast<std::uint16_t>(get(b, e, 2));
        const auto mi = static_cast<std::size_t>(get(b, e + 2, 8));
        ASSERT_EQ(b[mi], static_cast<std::uint8_t>(Opcode::MessageIndex));
        EXPECT_EQ(get(b, mi + 9, 2), ch);
        const auto n = static_cast<std::size_t>(get(b, mi + 11, 4)) / 16;
        for (std::size_t k = 0; k < n; ++k) {
          const auto t = get(b, mi + 15 + 16 * k, 8);
          const auto off = static_cast<std::size_t>(get(b, mi + 23 + 16 * k, 8));
          ASSERT_LT(off, usize);
          ASSERT_EQ(b[records + off], static_cast<std::uint8_t>(Opcode::Message));
          EXPECT_EQ(get(b, records + off + 9, 2), ch);
          EXPECT_EQ(get(b, records + off + 9 + 6, 8), t);
          ++indexed_messages;
        }
      }
    } else if (op == Opcode::Statistics) {
      ++stats;
      EXPECT_EQ(get(b, body, 8), 100U);         // messages
      EXPECT_EQ(get(b, body + 8, 2), 1U);       // schemas
      EXPECT_EQ(get(b, body + 10, 4), 2U);      // channels
      EXPECT_EQ(get(b, body + 18, 4), 1U);      // metadata
      EXPECT_EQ(get(b, body + 26, 8), 0U);      // first message time
      EXPECT_EQ(get(b, body + 34, 8), 99000U);  // last message time
    } else if (op == Opcode::MetadataIndex) {
      ++metadata;
      const auto m = static_cast<std::size_t>(get(b, body, 8));
      EXPECT_EQ(b[m], static_cast<std::uint8_t>(Opcode::Metadata));
    }
    at = body + len;
  }
  EXPECT_EQ(at, end);
  EXPECT_GT(chunks, 3);  // 512-byte chunks: many
  EXPECT_EQ(stats, 1);
  EXPECT_EQ(metadata, 1);
  EXPECT_EQ(indexed_messages, 100U);
}

TEST(McapWriter, FileEqualsMemoryAndOpenFailsCleanly) {
  const std::string path = ::testing::TempDir() + "/mcap_writer_test.mcap";
  {
    WriterOptions o;
    o.chunk_size = 512;
    auto w = McapWriter::open(path, o);
    ASSERT_TRUE(w.has_value());
    const auto s = w->add_schema("test.Value", "jsonschema", R"({"type":"object"})");
    const auto a = w->add_channel(s, "/a", "json", {{"unit", "m"}});
    const auto c = w->add_channel(s, "/c", "json");
    ASSERT_TRUE(w->write_metadata("airdock.time", {{"k", "v"}}).has_value());
    for (int i = 0; i < 100; ++i)
      ASSERT_TRUE(w->write_message(i % 3 == 0 ? c : a, 1000U * static_cast<unsigned>(i),
                                   "{\"v\":" + std::to_string(i) + "}"));
    ASSERT_TRUE(w->close().has_value());
  }
  Bytes file;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  for (int ch; (ch = std::fgetc(f)) != EOF;) file.push_back(static_cast<std::uint8_t>(ch));
  std::fclose(f);
  EXPECT_EQ(file, write_sample(512).b);
  EXPECT_EQ(McapWriter::open("/nonexistent-dir/x.mcap", {}).error(), McapError::OpenFailed);
}

TEST(McapWriter, DestructorClosesAnEmptyFile) {
  Bytes b;
  {
    auto w = McapWriter::in_memory({});
    auto moved = std::move(w);
    ASSERT_TRUE(moved.close().has_value());
    b = moved.bytes();
  }
  // magic, header, DataEnd, a Statistics record, its SummaryOffset, footer, magic.
  EXPECT_TRUE(std::equal(kMagic, kMagic + 8, b.end() - 8));
  EXPECT_EQ(b[8], static_cast<std::uint8_t>(Opcode::Header));
}

}  // namespace
