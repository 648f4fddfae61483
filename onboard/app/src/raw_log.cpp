// SPDX-License-Identifier: MIT
#include "airdock/app/raw_log.hpp"

#include <cstring>

#include "airdock/le_bytes.hpp"

namespace airdock::app {

const char* to_string(RecordKind k) {
  switch (k) {
    case RecordKind::AutopilotRx:
      return "autopilot";
    case RecordKind::GnssRx:
      return "gnss";
    case RecordKind::LeaderGnssRx:
      return "leader_gnss";
    case RecordKind::CommandRx:
      return "command";
    case RecordKind::Tick:
      return "tick";
    case RecordKind::Config:
      return "config";
    case RecordKind::GateRx:
      return "gate_can";
    case RecordKind::CameraTag:
      return "camera_tag";
    case RecordKind::Calibration:
      return "calibration";
    case RecordKind::CameraFrame:
      return "camera_frame";
    case RecordKind::WallClock:
      return "wall_clock";
  }
  return "?";
}

const char* to_string(LogError e) {
  switch (e) {
    case LogError::OpenFailed:
      return "cannot open the log file";
    case LogError::BadMagic:
      return "not an airdock log (bad magic)";
    case LogError::Truncated:
      return "record cut off at the end of the log";
    case LogError::BadKind:
      return "unknown record kind";
    case LogError::TooLong:
      return "record longer than the limit";
    case LogError::WriteFailed:
      return "log write failed";
    case LogError::kCount:
      break;
  }
  return "?";
}

Expected<LogWriter, LogError> LogWriter::open(const std::string& path) {
  LogWriter w;
  w.f_ = std::fopen(path.c_str(), "wb");
  if (!w.f_) return unexpected(LogError::OpenFailed);
  if (std::fwrite(kLogMagic, 1, 7, w.f_) != 7) return unexpected(LogError::WriteFailed);
  return w;
}

LogWriter& LogWriter::operator=(LogWriter&& o) noexcept {
  if (this != &o) {
    if (f_) std::fclose(f_);
    f_ = o.f_;
    o.f_ = nullptr;
  }
  return *this;
}

LogWriter::~LogWriter() {
  if (f_) std::fclose(f_);
}

Expected<void, LogError> LogWriter::write(RecordKind kind, micros_t t_us,
                                          std::span<const std::uint8_t> data) {
  if (!f_) return unexpected(LogError::WriteFailed);
  if (data.size() > kMaxRecordLen) return unexpected(LogError::TooLong);
  std::uint8_t h[13];
  h[0] = static_cast<std::uint8_t>(kind);
  le::put(h, 1, static_cast<std::uint64_t>(t_us), 8);
  const auto n = static_cast<std::uint32_t>(data.size());
  le::put(h, 9, n, 4);
  if (std::fwrite(h, 1, sizeof h, f_) != sizeof h ||
      (n != 0 && std::fwrite(data.data(), 1, n, f_) != n))
    return unexpected(LogError::WriteFailed);
  return {};
}

void LogWriter::flush() {
  if (f_) std::fflush(f_);
}

Expected<LogReader, LogError> LogReader::open(const std::string& path) {
  LogReader r;
  r.f_ = std::fopen(path.c_str(), "rb");
  if (!r.f_) return unexpected(LogError::OpenFailed);
  char m[7];
  if (std::fread(m, 1, 7, r.f_) != 7 || std::memcmp(m, kLogMagic, 7) != 0)
    return unexpected(LogError::BadMagic);
  return r;
}

LogReader& LogReader::operator=(LogReader&& o) noexcept {
  if (this != &o) {
    if (f_) std::fclose(f_);
    f_ = o.f_;
    o.f_ = nullptr;
  }
  return *this;
}

LogReader::~LogReader() {
  if (f_) std::fclose(f_);
}

std::optional<Expected<Record, LogError>> LogReader::next() {
  if (!f_) return std::nullopt;
  std::uint8_t h[13];
  const std::size_t got = std::fread(h, 1, sizeof h, f_);
  if (got == 0) return std::nullopt;
  if (got != sizeof h) return Expected<Record, LogError>(unexpected(LogError::Truncated));
  Record r;
  if (h[0] == 0 || h[0] > static_cast<std::uint8_t>(RecordKind::kMax))
    return Expected<Record, LogError>(unexpected(LogError::BadKind));
  r.kind = static_cast<RecordKind>(h[0]);
  r.t_us = static_cast<micros_t>(le::get(h, 1, 8));
  const auto n = static_cast<std::uint32_t>(le::get(h, 9, 4));
  if (n > kMaxRecordLen) return Expected<Record, LogError>(unexpected(LogError::TooLong));
  r.data.resize(n);
  if (n != 0 && std::fread(r.data.data(), 1, n, f_) != n)
    return Expected<Record, LogError>(unexpected(LogError::Truncated));
  return Expected<Record, LogError>(std::move(r));
}

}  // namespace airdock::app
