// SPDX-License-Identifier: MIT
// Grey images from camera formats and files: YUYV luma, GREY with a row stride, JPEG (encoded
// here with TurboJPEG, decoded by JpegDecoder) including a Motion-JPEG frame without Huffman
// tables, truncated and wrong-size frames, and .pgm / .jpg files.
#include "airdock/io/gray_image.hpp"

#include <gtest/gtest.h>
#include <turbojpeg.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace airdock::io::image;
using namespace std::string_literals;

namespace {

// A test pattern with structure at every scale: a gradient plus a checkerboard of 8-px squares.
std::vector<std::uint8_t> pattern(int w, int h) {
  std::vector<std::uint8_t> p(static_cast<std::size_t>(w * h));
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      p[static_cast<std::size_t>(r * w + c)] =
          static_cast<std::uint8_t>(((r / 8 + c / 8) % 2 ? 180 : 40) + (c * 40) / w);
  return p;
}

// Encodes grey pixels as a baseline JPEG (TurboJPEG, quality q).
std::vector<std::uint8_t> encode_jpeg(const std::vector<std::uint8_t>& px, int w, int h,
                                      int q = 95) {
  tjhandle t = tjInitCompress();
  unsigned char* out = nullptr;
  unsigned long size = 0;
  EXPECT_EQ(tjCompress2(t, px.data(), w, w, h, TJPF_GRAY, &out, &size, TJSAMP_GRAY, q, 0), 0)
      << tjGetErrorStr2(t);
  std::vector<std::uint8_t> v(out, out + size);
  tjFree(out);
  tjDestroy(t);
  return v;
}

// Removes every DHT segment (marker FF C4), as UVC cameras send Motion-JPEG frames.
std::vector<std::uint8_t> strip_huffman_tables(const std::vector<std::uint8_t>& j) {
  std::vector<std::uint8_t> out;
  std::size_t i = 0;
  int removed = 0;
  while (i + 3 < j.size()) {
    if (j[i] == 0xFF && j[i + 1] == 0xC4) {
      i += 2 + (static_cast<std::size_t>(j[i + 2]) << 8 | j[i + 3]);
      ++removed;
      continue;
    }
    if (j[i] == 0xFF && j[i + 1] == 0xDA) break;  // start of scan: the rest is entropy-coded
    out.push_back(j[i++]);
  }
  out.insert(out.end(), j.begin() + static_cast<std::ptrdiff_t>(i), j.end());
  EXPECT_GE(removed, 1);
  return out;
}

double mean_abs_diff(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += std::abs(int(a[i]) - int(b[i]));
  return s / static_cast<double>(a.size());
}

}  // namespace

TEST(GrayImage, YuyvKeepsTheLumaBytesAndHonoursTheStride) {
  const int w = 4, h = 2;
  const std::size_t stride = 12;  // 8 bytes of pixels + 4 of padding per row
  std::vector<std::uint8_t> yuyv(stride * h, 0xEE);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      yuyv[static_cast<std::size_t>(r) * stride + 2 * c] = static_cast<std::uint8_t>(10 * r + c);
      yuyv[static_cast<std::size_t>(r) * stride + 2 * c + 1] = 128;  // chroma
    }
  auto g = yuyv_to_gray(yuyv, w, h, stride);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->width, 4);
  EXPECT_EQ(g->pixels, (std::vector<std::uint8_t>{0, 1, 2, 3, 10, 11, 12, 13}));
  // The last row need not carry its padding; one byte less is short.
  yuyv.resize(stride + 8);
  EXPECT_TRUE(yuyv_to_gray(yuyv, w, h, stride));
  yuyv.pop_back();
  EXPECT_EQ(yuyv_to_gray(yuyv, w, h, stride).error(), ImageError::ShortBuffer);
  EXPECT_EQ(yuyv_to_gray(yuyv, 3, h).error(), ImageError::BadSize);     // odd width
  EXPECT_EQ(yuyv_to_gray(yuyv, w, h, 6).error(), ImageError::BadSize);  // stride < row
  EXPECT_EQ(yuyv_to_gray(yuyv, 0, h).error(), ImageError::BadSize);
}

TEST(GrayImage, GreyCopiesRowsWithoutThePadding) {
  std::vector<std::uint8_t> grey = {1, 2, 3, 99, 4, 5, 6};
  auto g = grey_copy(grey, 3, 2, 4);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->pixels, (std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(grey_copy(grey, 3, 3, 4).error(), ImageError::ShortBuffer);
}

TEST(GrayImage, JpegDecodesToGreyCloseToTheOriginal) {
  const int w = 64, h = 48;
  const auto px = pattern(w, h);
  const auto jpg = encode_jpeg(px, w, h);
  JpegDecoder d;
  auto g = d.decode(jpg, w, h);
  ASSERT_TRUE(g) << d.last_message();
  EXPECT_EQ(g->width, w);
  EXPECT_EQ(g->height, h);
  EXPECT_LT(mean_abs_diff(g->pixels, px), 3.0);  // quality 95: a few grey levels at the edges
  // The same decoder, frame after frame.
  auto g2 = d.decode(jpg);
  ASSERT_TRUE(g2);
  EXPECT_EQ(g2->pixels, g->pixels);
}

TEST(GrayImage, MotionJpegWithoutHuffmanTablesDecodesWithTheStandardOnes) {
  const int w = 32, h = 16;
  const auto px = pattern(w, h);
  // TurboJPEG's encoder writes the standard tables (ITU-T T.81 K.3), so stripping them and
  // decoding with libjpeg-turbo's defaults must give the identical image.
  const auto jpg = encode_jpeg(px, w, h);
  JpegDecoder d;
  auto with = d.decode(jpg);
  ASSERT_TRUE(with);
  auto without = d.decode(strip_huffman_tables(jpg));
  ASSERT_TRUE(without) << d.last_message();
  EXPECT_EQ(without->pixels, with->pixels);
}

TEST(GrayImage, BadJpegFramesAreErrorsNotImages) {
  const int w = 64, h = 48;
  const auto jpg = encode_jpeg(pattern(w, h), w, h);
  JpegDecoder d;
  EXPECT_EQ(d.decode(jpg, 640, 480).error(), ImageError::SizeMismatch);
  std::vector<std::uint8_t> cut(jpg.begin(),
                                jpg.begin() + static_cast<std::ptrdiff_t>(jpg.size() / 2));
  EXPECT_EQ(d.decode(cut).error(), ImageError::BadJpeg);  // truncated: a warning, refused
  EXPECT_FALSE(d.last_message().empty());
  const std::vector<std::uint8_t> junk = {0x00, 0x11, 0x22, 0x33};
  EXPECT_EQ(d.decode(junk).error(), ImageError::BadJpeg);
  EXPECT_EQ(d.decode({}).error(), ImageError::BadJpeg);
}

TEST(GrayImage, ReadsPgmAndJpegFilesAndRefusesOthers) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("airdock_io_gray_image_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir / name, std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return (dir / name).string();
  };
  // A comment in the header, maxval 255.
  auto g = read_gray_file(
      write("a.pgm", std::string("P5\n# airdock\n3 2\n255\n") + "\x01\x02\x03\x04\x05\x06"));
  ASSERT_TRUE(g);
  EXPECT_EQ(g->width, 3);
  EXPECT_EQ(g->pixels, (std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6}));
  // maxval 15 is scaled to 0..255.
  g = read_gray_file(write("b.PGM", "P5 2 1 15 \x0f\x00"s));
  ASSERT_TRUE(g);
  EXPECT_EQ(g->pixels, (std::vector<std::uint8_t>{255, 0}));
  EXPECT_EQ(read_gray_file(write("c.pgm", "P5 3 2 255 \x01\x02")).error(), ImageError::BadPgm);
  EXPECT_EQ(read_gray_file(write("d.pgm", "P2 1 1 255 7")).error(), ImageError::BadPgm);  // ASCII
  EXPECT_EQ(read_gray_file(write("big.pgm", "P5 999999999 999999999 255 \x01")).error(),
            ImageError::BadPgm);
  EXPECT_EQ(read_gray_file(write("e.pgm", "P5 1 1 65535 \x01\x02")).error(), ImageError::BadPgm);
  const auto px = pattern(16, 8);
  const auto jpg = encode_jpeg(px, 16, 8);
  g = read_gray_file(write("f.jpg", std::string(jpg.begin(), jpg.end())));
  ASSERT_TRUE(g);
  EXPECT_EQ(g->width, 16);
  EXPECT_EQ(read_gray_file(write("g.jpeg", "not a jpeg")).error(), ImageError::BadJpeg);
  EXPECT_EQ(read_gray_file(write("h.png", "\x89PNG")).error(), ImageError::UnknownType);
  EXPECT_EQ(read_gray_file((dir / "missing.pgm").string()).error(), ImageError::CannotRead);
  std::filesystem::remove_all(dir);
}
