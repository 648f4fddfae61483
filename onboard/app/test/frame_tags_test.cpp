// SPDX-License-Identifier: MIT
// FrameTags on drawn frames: the real detector finds the tag in a whole frame and in the same
// frame streamed as datagrams (identical corners), counts frames without a tag, of the wrong size
// and broken datagrams.
#include "airdock/app/frame_tags.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "airdock/perception/tag_family.hpp"

namespace airdock::app {
namespace {

perception::CameraCalibration calib() {
  return perception::pinhole(640, 480, 90.0 * std::numbers::pi / 180.0);
}

// tag36h11 id 0, `cell` px per cell, its bitmap's top-left at (x0, y0), on a grey background.
cv::Mat draw_tag(int x0, int y0, int cell, int& border_px) {
  cv::Mat img(480, 640, CV_8UC1, cv::Scalar(160));
  const auto bm = perception::tag_bitmap("tag36h11", 0);
  const int n = bm->total_width;
  cv::Mat tex(n, n, CV_8UC1);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      tex.at<std::uint8_t>(r, c) = bm->pixels[static_cast<std::size_t>(r * n + c)] > 127 ? 215 : 25;
  cv::Mat big;
  cv::resize(tex, big, cv::Size(n * cell, n * cell), 0, 0, cv::INTER_NEAREST);
  // One more white cell around the family's ring, as a printed tag has.
  cv::rectangle(img, cv::Rect(x0 - cell, y0 - cell, (n + 2) * cell, (n + 2) * cell),
                cv::Scalar(215), cv::FILLED);
  big.copyTo(img(cv::Rect(x0, y0, n * cell, n * cell)));
  border_px = bm->width_at_border * cell;
  return img;
}

perception::ImageView view(const cv::Mat& m) {
  return {m.data, m.cols, m.rows, static_cast<int>(m.step[0])};
}

TEST(FrameTags, FindsTheTagAndItsCornersInAWholeFrame) {
  auto ft = FrameTags::create(calib());
  ASSERT_TRUE(ft);
  int border = 0;
  const cv::Mat img = draw_tag(250, 150, 12, border);
  const auto o = (*ft)->on_frame(view(img), 1'000'123);
  ASSERT_TRUE(o);
  EXPECT_EQ(o->t_capture_us, 1'000'123);
  // The black border square spans [x0 + cell, x0 + cell + border) in pixel edges; corners sit on
  // those edges (OpenCV convention: pixel centres at integers, so edges at -0.5).
  const double lo_x = 250 + 12 - 0.5, hi_x = lo_x + border;
  const double lo_y = 150 + 12 - 0.5, hi_y = lo_y + border;
  for (const auto& c : o->corners_px) {
    EXPECT_LT(std::min(std::abs(c.x() - lo_x), std::abs(c.x() - hi_x)), 1.0) << c.transpose();
    EXPECT_LT(std::min(std::abs(c.y() - lo_y), std::abs(c.y() - hi_y)), 1.0) << c.transpose();
  }
  EXPECT_EQ((*ft)->counters().frames, 1u);
  EXPECT_EQ((*ft)->counters().tags, 1u);
}

TEST(FrameTags, AStreamedFrameGivesTheSameCornersAsTheWholeFrame) {
  auto whole = FrameTags::create(calib());
  auto streamed = FrameTags::create(calib());
  ASSERT_TRUE(whole && streamed);
  int border = 0;
  const cv::Mat img = draw_tag(300, 200, 9, border);
  const auto a = (*whole)->on_frame(view(img), 77);
  ASSERT_TRUE(a);
  ASSERT_TRUE(img.isContinuous());
  const auto dgs = io::frames::encode_frame({img.data, img.total()}, 640, 480, 1, 77);
  ASSERT_EQ(dgs.size(), 6u);
  std::optional<TagObservation> b;
  for (std::size_t k = 0; k < dgs.size(); ++k) {
    b = (*streamed)->on_datagram(dgs[k]);
    if (k + 1 < dgs.size()) {
      EXPECT_FALSE(b) << "observation before the frame was complete";
    }
  }
  ASSERT_TRUE(b);
  EXPECT_EQ(b->t_capture_us, 77);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(b->corners_px[i], a->corners_px[i]);
}

TEST(FrameTags, CountsEmptyFramesWrongSizesAndBrokenDatagrams) {
  auto ft = FrameTags::create(calib());
  ASSERT_TRUE(ft);
  const cv::Mat blank(480, 640, CV_8UC1, cv::Scalar(160));
  EXPECT_FALSE((*ft)->on_frame(view(blank), 1));
  EXPECT_EQ((*ft)->counters().no_tag, 1u);
  const cv::Mat small(240, 320, CV_8UC1, cv::Scalar(160));
  EXPECT_FALSE((*ft)->on_frame(view(small), 2));
  EXPECT_EQ((*ft)->counters().wrong_size, 1u);
  EXPECT_EQ((*ft)->counters().frames, 1u);
  // A streamed frame with one chunk broken, then repeated intact: the frame still completes.
  int border = 0;
  const cv::Mat img = draw_tag(100, 100, 10, border);
  auto dgs = io::frames::encode_frame({img.data, img.total()}, 640, 480, 5, 3);
  auto broken = dgs[2];
  broken.resize(broken.size() - 1);
  EXPECT_FALSE((*ft)->on_datagram(broken));
  EXPECT_EQ((*ft)->stream_stats().error_count(io::frames::FrameWireError::BadChunk), 1u);
  std::optional<TagObservation> o;
  for (const auto& d : dgs) o = (*ft)->on_datagram(d);
  ASSERT_TRUE(o);
  EXPECT_EQ((*ft)->counters().tags, 1u);
}

}  // namespace
}  // namespace airdock::app

namespace airdock::app {
namespace {

TEST(FrameTags, FrameRecordsRoundTripAndTheSinkSeesEveryFrameBeforeDetection) {
  int border = 0;
  const cv::Mat img = draw_tag(200, 120, 10, border);
  // A strided view (a region of a wider buffer) is packed without padding.
  cv::Mat wide(480, 700, CV_8UC1, cv::Scalar(7));
  img.copyTo(wide(cv::Rect(0, 0, 640, 480)));
  const perception::ImageView strided{wide.data, 640, 480, static_cast<int>(wide.step[0])};
  const auto rec = encode_frame_record(strided, -42);
  ASSERT_EQ(rec.size(), kFrameRecordHeader + 640U * 480U);
  const auto f = decode_frame_record(rec);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->t_capture_us, -42);
  EXPECT_EQ(f->image.width, 640);
  EXPECT_EQ(f->image.height, 480);
  EXPECT_EQ(f->image.stride_bytes, 640);
  for (int r = 0; r < 480; ++r)
    ASSERT_EQ(std::memcmp(f->image.data + r * 640, img.ptr(r), 640), 0) << "row " << r;
  // Wrong lengths and empty sizes are refused.
  EXPECT_FALSE(decode_frame_record({rec.data(), rec.size() - 1}));
  EXPECT_FALSE(decode_frame_record({rec.data(), 11}));
  auto zero = rec;
  zero[8] = zero[9] = 0;
  EXPECT_FALSE(decode_frame_record(zero));
  // The sink sees each frame (not the wrong-sized one) and the detector's answer on the logged
  // frame equals the live one.
  auto ft = FrameTags::create(calib());
  ASSERT_TRUE(ft);
  std::vector<std::vector<std::uint8_t>> logged;
  (*ft)->set_frame_sink([&](const perception::ImageView& v, micros_t t) {
    logged.push_back(encode_frame_record(v, t));
  });
  const auto live = (*ft)->on_frame(view(img), 5);
  const cv::Mat small(240, 320, CV_8UC1, cv::Scalar(1));
  (void)(*ft)->on_frame(view(small), 6);
  ASSERT_EQ(logged.size(), 1U);
  auto again = FrameTags::create(calib());
  const auto g = decode_frame_record(logged[0]);
  ASSERT_TRUE(g && live);
  const auto redo = (*again)->on_frame(g->image, g->t_capture_us);
  ASSERT_TRUE(redo);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(redo->corners_px[k], live->corners_px[k]);
}

}  // namespace
}  // namespace airdock::app
