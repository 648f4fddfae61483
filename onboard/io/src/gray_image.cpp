// SPDX-License-Identifier: MIT
#include "airdock/io/gray_image.hpp"

#include <turbojpeg.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>
#include <iterator>

namespace airdock::io::image {

const char* to_string(ImageError e) {
  switch (e) {
    case ImageError::BadSize:
      return "image size not positive or row stride shorter than a row";
    case ImageError::ShortBuffer:
      return "fewer image bytes than the size needs";
    case ImageError::SizeMismatch:
      return "the JPEG's size differs from the configured one";
    case ImageError::BadJpeg:
      return "JPEG data could not be decoded";
    case ImageError::BadPgm:
      return "not a binary 8-bit PGM (P5, maxval 1..255) or its pixels are cut short";
    case ImageError::CannotRead:
      return "image file cannot be read";
    case ImageError::UnknownType:
      return "image file is neither .pgm nor .jpg/.jpeg";
    case ImageError::kCount:
      break;
  }
  return "?";
}

namespace {

// Checks the geometry of a packed format of bytes_per_pixel and returns the row stride in bytes.
Expected<std::size_t, ImageError> checked_stride(std::size_t size, int width, int height,
                                                 std::size_t bytesperline,
                                                 std::size_t bytes_per_pixel) {
  if (width <= 0 || height <= 0) return unexpected(ImageError::BadSize);
  const std::size_t row = static_cast<std::size_t>(width) * bytes_per_pixel;
  const std::size_t stride = bytesperline == 0 ? row : bytesperline;
  if (stride < row) return unexpected(ImageError::BadSize);
  // The last row need not be padded to the stride.
  if (size < stride * static_cast<std::size_t>(height - 1) + row)
    return unexpected(ImageError::ShortBuffer);
  return stride;
}

GrayImage blank(int width, int height) {
  GrayImage g;
  g.width = width;
  g.height = height;
  g.pixels.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  return g;
}

}  // namespace

Expected<GrayImage, ImageError> yuyv_to_gray(std::span<const std::uint8_t> data, int width,
                                             int height, std::size_t bytesperline) {
  // YUYV carries one luma byte per pixel at even offsets; 4:2:2 needs an even width.
  if (width % 2 != 0) return unexpected(ImageError::BadSize);
  const auto stride = checked_stride(data.size(), width, height, bytesperline, 2);
  if (!stride) return unexpected(stride.error());
  GrayImage g = blank(width, height);
  for (int r = 0; r < height; ++r) {
    const std::uint8_t* src = data.data() + static_cast<std::size_t>(r) * *stride;
    std::uint8_t* dst =
        g.pixels.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(width);
    for (int c = 0; c < width; ++c) dst[c] = src[2 * c];
  }
  return g;
}

Expected<GrayImage, ImageError> grey_copy(std::span<const std::uint8_t> data, int width, int height,
                                          std::size_t bytesperline) {
  const auto stride = checked_stride(data.size(), width, height, bytesperline, 1);
  if (!stride) return unexpected(stride.error());
  GrayImage g = blank(width, height);
  for (int r = 0; r < height; ++r)
    std::memcpy(g.pixels.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(width),
                data.data() + static_cast<std::size_t>(r) * *stride,
                static_cast<std::size_t>(width));
  return g;
}

JpegDecoder::JpegDecoder() : handle_(tjInitDecompress()) {}

JpegDecoder::~JpegDecoder() {
  if (handle_) tjDestroy(static_cast<tjhandle>(handle_));
}

Expected<GrayImage, ImageError> JpegDecoder::decode(std::span<const std::uint8_t> jpeg,
                                                    int expect_width, int expect_height) {
  auto* h = static_cast<tjhandle>(handle_);
  if (!h) {
    message_ = "tjInitDecompress failed";
    return unexpected(ImageError::BadJpeg);
  }
  if (jpeg.empty()) {
    message_ = "empty JPEG buffer";
    return unexpected(ImageError::BadJpeg);
  }
  int w = 0, h_px = 0, subsamp = 0, colorspace = 0;
  if (tjDecompressHeader3(h, jpeg.data(), static_cast<unsigned long>(jpeg.size()), &w, &h_px,
                          &subsamp, &colorspace) != 0) {
    message_ = tjGetErrorStr2(h);
    return unexpected(ImageError::BadJpeg);
  }
  if (w <= 0 || h_px <= 0) return unexpected(ImageError::BadJpeg);
  if ((expect_width > 0 && w != expect_width) || (expect_height > 0 && h_px != expect_height))
    return unexpected(ImageError::SizeMismatch);
  GrayImage g = blank(w, h_px);
  // TJFLAG_STOPONWARNING: a truncated or damaged frame is an error, not a half-grey image.
  if (tjDecompress2(h, jpeg.data(), static_cast<unsigned long>(jpeg.size()), g.pixels.data(), w, w,
                    h_px, TJPF_GRAY, TJFLAG_STOPONWARNING) != 0) {
    message_ = tjGetErrorStr2(h);
    return unexpected(ImageError::BadJpeg);
  }
  message_.clear();
  return g;
}

namespace {

// PGM (netpbm): "P5", whitespace, width, height, maxval (each separated by whitespace, '#'
// comments allowed between them), one whitespace byte, then width*height bytes.
Expected<GrayImage, ImageError> parse_pgm(const std::vector<std::uint8_t>& b) {
  std::size_t i = 0;
  const auto skip_space = [&] {
    while (i < b.size()) {
      if (b[i] == '#') {
        while (i < b.size() && b[i] != '\n') ++i;
      } else if (std::isspace(b[i])) {
        ++i;
      } else {
        break;
      }
    }
  };
  const auto number = [&]() -> long {
    skip_space();
    long v = 0;
    std::size_t digits = 0;
    while (i < b.size() && std::isdigit(b[i]) && digits < 9) {
      v = v * 10 + (b[i] - '0');
      ++i;
      ++digits;
    }
    return digits == 0 ? -1 : v;
  };
  if (b.size() < 2 || b[0] != 'P' || b[1] != '5') return unexpected(ImageError::BadPgm);
  i = 2;
  const long w = number(), h = number(), maxval = number();
  // 65535 a side keeps width * height exact in a 32-bit size_t (armhf) and the sizes in an int.
  if (w <= 0 || h <= 0 || w > 65535 || h > 65535 || maxval < 1 || maxval > 255 || i >= b.size() ||
      !std::isspace(b[i]))
    return unexpected(ImageError::BadPgm);
  ++i;  // the single whitespace byte before the raster
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  if (b.size() - i < n) return unexpected(ImageError::BadPgm);
  GrayImage g = blank(static_cast<int>(w), static_cast<int>(h));
  std::copy_n(b.begin() + static_cast<std::ptrdiff_t>(i), n, g.pixels.begin());
  if (maxval != 255)  // scale to the full 8-bit range
    for (auto& p : g.pixels)
      p = static_cast<std::uint8_t>(std::min<long>(255, (p * 255L + maxval / 2) / maxval));
  return g;
}

}  // namespace

Expected<GrayImage, ImageError> read_gray_file(const std::string& path) {
  std::string ext = path.substr(std::min(path.size(), path.find_last_of('.')));
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  const bool pgm = ext == ".pgm";
  if (!pgm && ext != ".jpg" && ext != ".jpeg") return unexpected(ImageError::UnknownType);
  std::ifstream f(path, std::ios::binary);
  if (!f) return unexpected(ImageError::CannotRead);
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)),
                                  std::istreambuf_iterator<char>());
  if (f.bad()) return unexpected(ImageError::CannotRead);
  if (pgm) return parse_pgm(bytes);
  JpegDecoder d;
  return d.decode(bytes);
}

}  // namespace airdock::io::image
