// SPDX-License-Identifier: MIT
#include "airdock/io/frame_stream.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

namespace airdock::io::frames {
namespace {

std::vector<std::uint8_t> test_image(int w, int h) {
  std::vector<std::uint8_t> img(static_cast<std::size_t>(w * h));
  for (std::size_t i = 0; i < img.size(); ++i)
    img[i] = static_cast<std::uint8_t>((i * 7 + i / 640) & 0xFF);
  return img;
}

TEST(FrameStream, A640x480FrameIsSixDatagramsWithTheDocumentedHeader) {
  const auto img = test_image(640, 480);
  const auto d = encode_frame(img, 640, 480, 0x01020304u, 1'234'567'890'123);
  ASSERT_EQ(d.size(), 6u);
  EXPECT_EQ(chunk_count(640, 480), 6u);
  for (std::size_t k = 0; k < 5; ++k) EXPECT_EQ(d[k].size(), kHeaderLen + kChunkPayload);
  EXPECT_EQ(d[5].size(), kHeaderLen + 640 * 480 - 5 * kChunkPayload);
  // Header bytes, little-endian, as the contract gives them.
  const std::vector<std::uint8_t> want{'A',  'D',  'F',  'R',  1, 1, 2,    0,    6,    0,
                                       0x80, 0x02, 0xE0, 0x01, 0, 0, 0x04, 0x03, 0x02, 0x01};
  EXPECT_TRUE(std::equal(want.begin(), want.end(), d[2].begin()));
  const auto h = decode_header(d[2]);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->chunk, 2);
  EXPECT_EQ(h->chunks, 6);
  EXPECT_EQ(h->width, 640);
  EXPECT_EQ(h->height, 480);
  EXPECT_EQ(h->frame_seq, 0x01020304u);
  EXPECT_EQ(h->t_capture_us, 1'234'567'890'123);
}

TEST(FrameStream, ReassemblesInAnyChunkOrderBitExact) {
  const auto img = test_image(640, 480);
  auto d = encode_frame(img, 640, 480, 7, 42);
  std::reverse(d.begin(), d.end());
  FrameAssembler a;
  for (std::size_t k = 0; k + 1 < d.size(); ++k) {
    auto p = a.push(d[k]);
    ASSERT_TRUE(p);
    EXPECT_FALSE(p->has_frame);
  }
  auto p = a.push(d.back());
  ASSERT_TRUE(p);
  ASSERT_TRUE(p->has_frame);
  EXPECT_EQ(p->frame.width, 640);
  EXPECT_EQ(p->frame.height, 480);
  EXPECT_EQ(p->frame.stride, 640);
  EXPECT_EQ(p->frame.frame_seq, 7u);
  EXPECT_EQ(p->frame.t_capture_us, 42);
  EXPECT_TRUE(std::equal(img.begin(), img.end(), p->frame.data));
  EXPECT_EQ(a.stats().frames_complete, 1u);
  EXPECT_EQ(a.stats().frames_dropped, 0u);
}

TEST(FrameStream, SmallFrameIsOneDatagram) {
  const auto img = test_image(16, 16);
  const auto d = encode_frame(img, 16, 16, 1, 5);
  ASSERT_EQ(d.size(), 1u);
  FrameAssembler a;
  auto p = a.push(d[0]);
  ASSERT_TRUE(p && p->has_frame);
  EXPECT_TRUE(std::equal(img.begin(), img.end(), p->frame.data));
}

TEST(FrameStream, EncoderRefusesAMismatchedOrOversizedImage) {
  const auto img = test_image(16, 16);
  EXPECT_TRUE(encode_frame(img, 16, 15, 1, 0).empty());
  EXPECT_TRUE(encode_frame({}, 0, 0, 1, 0).empty());
  std::vector<std::uint8_t> big(static_cast<std::size_t>(kMaxWidth + 1) * 2);
  EXPECT_TRUE(encode_frame(big, kMaxWidth + 1, 2, 1, 0).empty());
}

TEST(FrameStream, EveryMalformedDatagramHasItsOwnError) {
  const auto img = test_image(640, 480);
  const auto d = encode_frame(img, 640, 480, 3, 9);
  auto expect = [](std::vector<std::uint8_t> b, FrameWireError e) {
    FrameAssembler a;
    auto p = a.push(b);
    ASSERT_FALSE(p) << to_string(e);
    EXPECT_EQ(p.error(), e) << to_string(p.error());
    EXPECT_EQ(a.stats().error_count(e), 1u);
  };
  expect({d[0].begin(), d[0].begin() + 27}, FrameWireError::Truncated);
  expect({}, FrameWireError::Truncated);
  auto b = d[0];
  b[0] = 'X';
  expect(b, FrameWireError::BadMagic);
  b = d[0];
  b[4] = 2;
  expect(b, FrameWireError::BadVersion);
  b = d[0];
  b[5] = 3;
  expect(b, FrameWireError::BadFormat);
  b = d[0];
  b[10] = b[11] = 0;  // width 0
  expect(b, FrameWireError::BadGeometry);
  b = d[0];
  b[14] = 1;  // reserved
  expect(b, FrameWireError::BadGeometry);
  b = d[0];
  b[11] = 0x20;  // width 8192 + 128 > kMaxWidth
  expect(b, FrameWireError::BadGeometry);
  b = d[0];
  b[8] = 5;  // chunks 5 for a frame that needs 6
  expect(b, FrameWireError::BadChunk);
  b = d[0];
  b[6] = 6;  // chunk index 6 of 6
  expect(b, FrameWireError::BadChunk);
  b = d[0];
  b.pop_back();  // payload one byte short
  expect(b, FrameWireError::BadChunk);
  b = d[5];
  b.push_back(0);  // last payload one byte long
  expect(b, FrameWireError::BadChunk);
}

TEST(FrameStream, DuplicateInconsistentAndStaleChunksAreRejectedWithoutLosingTheFrame) {
  const auto img = test_image(640, 480);
  const auto d = encode_frame(img, 640, 480, 10, 100);
  FrameAssembler a;
  ASSERT_TRUE(a.push(d[0]));
  auto p = a.push(d[0]);
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error(), FrameWireError::Duplicate);
  auto other_time = encode_frame(img, 640, 480, 10, 101);
  p = a.push(other_time[1]);
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error(), FrameWireError::Inconsistent);
  const auto small = test_image(320, 240);
  p = a.push(encode_frame(small, 320, 240, 10, 100)[0]);
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error(), FrameWireError::Inconsistent);
  p = a.push(encode_frame(img, 640, 480, 9, 90)[1]);  // older frame
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error(), FrameWireError::Stale);
  for (std::size_t k = 1; k < d.size(); ++k) p = a.push(d[k]);
  ASSERT_TRUE(p && p->has_frame);
  EXPECT_TRUE(std::equal(img.begin(), img.end(), p->frame.data));
  // A late repeat of the completed frame.
  p = a.push(d[3]);
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error(), FrameWireError::Stale);
}

TEST(FrameStream, ANewerFrameAbandonsTheIncompleteOneAndSequenceWrapsAround) {
  const auto img = test_image(640, 480);
  const auto old_frame = encode_frame(img, 640, 480, 0xFFFFFFFFu, 1);
  auto next = test_image(640, 480);
  std::reverse(next.begin(), next.end());
  const auto new_frame = encode_frame(next, 640, 480, 0u, 2);  // newer across the wrap
  FrameAssembler a;
  for (std::size_t k = 0; k < 4; ++k) ASSERT_TRUE(a.push(old_frame[k]));
  Expected<FrameAssembler::Pushed, FrameWireError> p = FrameAssembler::Pushed{};
  for (const auto& dg : new_frame) p = a.push(dg);
  ASSERT_TRUE(p && p->has_frame);
  EXPECT_EQ(p->frame.frame_seq, 0u);
  EXPECT_TRUE(std::equal(next.begin(), next.end(), p->frame.data));
  EXPECT_EQ(a.stats().frames_dropped, 1u);
  EXPECT_EQ(a.stats().frames_complete, 1u);
  // The rest of the abandoned frame is now stale.
  p = a.push(old_frame[4]);
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error(), FrameWireError::Stale);
}

}  // namespace
}  // namespace airdock::io::frames
