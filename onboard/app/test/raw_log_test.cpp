// SPDX-License-Identifier: MIT
// Raw log: round trip, a record cut off by a power loss, and files that are not logs.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "airdock/app/raw_log.hpp"

using namespace airdock::app;

namespace {
std::string tmp(const char* name) {
  return (std::filesystem::temp_directory_path() /
          (std::string("airdock_log_") + std::to_string(::getpid()) + "_" + name))
      .string();
}
}  // namespace

TEST(RawLog, RoundTripAndTruncatedTail) {
  const std::string p = tmp("a.adlog");
  {
    auto w = LogWriter::open(p);
    ASSERT_TRUE(w);
    const std::uint8_t bytes[] = {0xFD, 1, 2, 3};
    ASSERT_TRUE(w->write(RecordKind::AutopilotRx, 1234567, bytes));
    ASSERT_TRUE(w->write(RecordKind::Tick, -5, {}));
    ASSERT_TRUE(w->write(RecordKind::GnssRx, INT64_MAX, bytes));
  }
  {
    auto r = LogReader::open(p);
    ASSERT_TRUE(r);
    auto a = r->next();
    ASSERT_TRUE(a && a->has_value());
    EXPECT_EQ(a->value().kind, RecordKind::AutopilotRx);
    EXPECT_EQ(a->value().t_us, 1234567);
    EXPECT_EQ(a->value().data, (std::vector<std::uint8_t>{0xFD, 1, 2, 3}));
    EXPECT_EQ(r->next()->value().t_us, -5);
    EXPECT_EQ(r->next()->value().t_us, INT64_MAX);
    EXPECT_FALSE(r->next().has_value());
  }
  std::filesystem::resize_file(p, std::filesystem::file_size(p) - 2);  // power loss mid-record
  auto r = LogReader::open(p);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->next()->has_value());
  EXPECT_TRUE(r->next()->has_value());
  EXPECT_EQ(r->next()->error(), LogError::Truncated);
  std::filesystem::remove(p);
}

TEST(RawLog, RejectsFilesThatAreNotLogs) {
  const std::string p = tmp("b.adlog");
  std::FILE* f = std::fopen(p.c_str(), "wb");
  std::fputs("hello, world", f);
  std::fclose(f);
  EXPECT_EQ(LogReader::open(p).error(), LogError::BadMagic);
  f = std::fopen(p.c_str(), "wb");
  std::fwrite("ADLOG1\n", 1, 7, f);
  const std::uint8_t rec[13] = {99, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  std::fwrite(rec, 1, 13, f);
  const std::uint8_t big[13] = {1, 0, 0, 0, 0, 0, 0, 0, 0, 0xFF, 0xFF, 0xFF, 0x7F};
  std::fwrite(big, 1, 13, f);
  std::fclose(f);
  auto r = LogReader::open(p);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->next()->error(), LogError::BadKind);
  EXPECT_EQ(r->next()->error(), LogError::TooLong);
  EXPECT_EQ(LogReader::open(tmp("none")).error(), LogError::OpenFailed);
  std::filesystem::remove(p);
}

// A camera frame (log.camera_frames_every) is the largest record: a 640 x 480 image fits, one
// above kMaxRecordLen is refused by the writer and the reader.
TEST(RawLog, CameraFramesFitAndOversizedRecordsAreRefused) {
  const std::string p = tmp("c.adlog");
  {
    auto w = LogWriter::open(p);
    ASSERT_TRUE(w);
    std::vector<std::uint8_t> frame(12 + 640 * 480, 0x5A);
    ASSERT_TRUE(w->write(RecordKind::CameraFrame, 7, frame));
    std::vector<std::uint8_t> huge(kMaxRecordLen + 1);
    EXPECT_EQ(w->write(RecordKind::CameraFrame, 8, huge).error(), LogError::TooLong);
  }
  auto r = LogReader::open(p);
  ASSERT_TRUE(r);
  const auto a = r->next();
  ASSERT_TRUE(a && a->has_value());
  EXPECT_EQ(a->value().kind, RecordKind::CameraFrame);
  EXPECT_EQ(a->value().data.size(), 12U + 640U * 480U);
  EXPECT_STREQ(to_string(RecordKind::CameraFrame), "camera_frame");
  EXPECT_FALSE(r->next().has_value());
  std::filesystem::remove(p);
}
