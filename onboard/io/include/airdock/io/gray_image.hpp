// SPDX-License-Identifier: MIT
// 8-bit grey images from what cameras and calibration folders deliver, without OpenCV's videoio
// or imgcodecs (they bring FFmpeg, GStreamer and GDAL onto the vehicle: docs/io.md).
// Inputs:
//   yuyv_to_gray  V4L2_PIX_FMT_YUYV (YUV 4:2:2 packed, Y0 U Y1 V): the luma bytes are the grey
//                 image (BT.601 Y', what the AprilTag detector wants; no colour maths).
//   grey_copy     V4L2_PIX_FMT_GREY (8-bit luma), rows of bytesperline >= width.
//   JpegDecoder   JPEG / V4L2_PIX_FMT_MJPEG through libjpeg-turbo's TurboJPEG API, decoded
//                 straight to grey (TJPF_GRAY: the Y channel, chroma never upsampled). Motion-JPEG
//                 frames without Huffman tables (UVC cameras omit them) decode with the standard
//                 tables of ITU-T T.81 K.3, which libjpeg-turbo supplies.
//   read_gray_file  a .pgm (binary P5, maxval <= 255) or .jpg / .jpeg file.
// Output: GrayImage, row-major, stride = width. Every size is checked against the buffer: a short
// or corrupt frame is an error (ImageError), never a read past its end or a half-filled image
// passed on as good (a JPEG with a libjpeg warning, e.g. truncated data, is refused too).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "airdock/expected.hpp"

namespace airdock::io::image {

struct GrayImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // row-major, width * height
};

enum class ImageError : std::uint8_t {
  BadSize,       // width/height not positive, or a stride shorter than a row
  ShortBuffer,   // fewer bytes than the size needs
  SizeMismatch,  // the JPEG's own size differs from the expected one
  BadJpeg,       // the JPEG decoder refused the data (corrupt, truncated, not a JPEG)
  BadPgm,        // not a binary 8-bit PGM (P5, maxval 1..255), or its pixels are cut short
  CannotRead,    // the file cannot be opened or read
  UnknownType,   // a file name that is neither .pgm nor .jpg / .jpeg
  kCount
};
const char* to_string(ImageError e);

// bytesperline: the driver's row length in bytes (0: tightly packed, 2 * width for YUYV).
Expected<GrayImage, ImageError> yuyv_to_gray(std::span<const std::uint8_t> data, int width,
                                             int height, std::size_t bytesperline = 0);
Expected<GrayImage, ImageError> grey_copy(std::span<const std::uint8_t> data, int width, int height,
                                          std::size_t bytesperline = 0);

// One TurboJPEG decompressor, reused frame after frame (one thread).
class JpegDecoder {
 public:
  JpegDecoder();
  ~JpegDecoder();
  JpegDecoder(const JpegDecoder&) = delete;
  JpegDecoder& operator=(const JpegDecoder&) = delete;
  // expect_width/height > 0: the image must be that size (SizeMismatch otherwise).
  Expected<GrayImage, ImageError> decode(std::span<const std::uint8_t> jpeg, int expect_width = 0,
                                         int expect_height = 0);
  // The decoder's last message (libjpeg-turbo's text), for logs.
  const std::string& last_message() const { return message_; }

 private:
  void* handle_ = nullptr;  // tjhandle
  std::string message_;
};

Expected<GrayImage, ImageError> read_gray_file(const std::string& path);

}  // namespace airdock::io::image
