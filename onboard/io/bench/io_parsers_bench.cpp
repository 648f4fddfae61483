// SPDX-License-Identifier: MIT
// Parser hot paths: MAVLink stream parsing and SET_ATTITUDE_TARGET encoding (the control-rate
// output), UBX stream parsing, geodetic -> NED. Timings are reported, never asserted.
#include <benchmark/benchmark.h>

#include <vector>

#include "airdock/io/geodetic.hpp"
#include "airdock/io/mavlink_messages.hpp"
#include "airdock/io/ubx.hpp"

using namespace airdock::io;

static void BM_MavlinkParseStream(benchmark::State& st) {
  // A PX4-like mix: ATTITUDE_QUATERNION, LOCAL_POSITION_NED, HIGHRES_IMU, HEARTBEAT.
  std::vector<std::uint8_t> s;
  mavlink::Sender tx(1, 1);
  std::array<std::uint8_t, mavlink::kMaxFrameLen> buf{};
  for (int i = 0; i < 100; ++i) {
    std::size_t n = tx.encode(
        mavlink::AttitudeQuaternion{
            static_cast<std::uint32_t>(i), 1, 0.01F, 0.02F, 0.3F, 0.1F, 0.2F, 0.3F, {}},
        buf);
    s.insert(s.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
    n = tx.encode(
        mavlink::LocalPositionNed{static_cast<std::uint32_t>(i), 1, 2, -3, 0.1F, 0.2F, 0.3F}, buf);
    s.insert(s.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
    mavlink::HighresImu imu;
    imu.time_usec = static_cast<std::uint64_t>(i) * 4000;
    imu.zacc = -9.8F;
    n = tx.encode(imu, buf);
    s.insert(s.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
    if (i % 10 == 0) {
      n = tx.encode(mavlink::Heartbeat{2, 12, 129, 6U << 16, 4, 3}, buf);
      s.insert(s.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
    }
  }
  for (auto _ : st) {
    mavlink::FrameParser p;
    p.feed(s);
    std::size_t frames = 0;
    while (auto r = p.next()) frames += r->has_value();
    benchmark::DoNotOptimize(frames);
  }
  st.SetBytesProcessed(static_cast<std::int64_t>(st.iterations() * s.size()));
  st.counters["frames"] = 310;
}
BENCHMARK(BM_MavlinkParseStream);

static void BM_MavlinkEncodeSetpoint(benchmark::State& st) {
  mavlink::Sender tx(1, 191);
  std::array<std::uint8_t, mavlink::kMaxFrameLen> buf{};
  mavlink::SetAttitudeTarget s;
  s.q = {0.99F, 0.01F, 0.05F, 0.1F};
  s.thrust = 0.55F;
  s.type_mask = 7;
  for (auto _ : st) {
    s.time_boot_ms++;
    benchmark::DoNotOptimize(tx.encode(s, buf));
  }
}
BENCHMARK(BM_MavlinkEncodeSetpoint);

static void BM_UbxParseNavPvt(benchmark::State& st) {
  std::vector<std::uint8_t> s;
  for (int i = 0; i < 100; ++i) {
    ubx::NavPvt p;
    p.itow_ms = static_cast<std::uint32_t>(i * 100);
    p.flags = 0x83;
    const auto f = ubx::encode(p);
    s.insert(s.end(), f.begin(), f.end());
  }
  for (auto _ : st) {
    ubx::UbxParser p;
    p.feed(s);
    std::size_t ok = 0;
    while (auto r = p.next())
      if (r->has_value()) ok += ubx::decode_nav_pvt(r->value()).has_value();
    benchmark::DoNotOptimize(ok);
  }
  st.SetBytesProcessed(static_cast<std::int64_t>(st.iterations() * s.size()));
}
BENCHMARK(BM_UbxParseNavPvt);

static void BM_GeodeticToNed(benchmark::State& st) {
  auto ned = geo::LocalNed::make({0.7125, -1.6877, 350}).value();
  geo::Geodetic g{0.71251, -1.68771, 352};
  for (auto _ : st) {
    g.h_m += 1e-9;
    benchmark::DoNotOptimize(ned.to_ned(g));
  }
}
BENCHMARK(BM_GeodeticToNed);

BENCHMARK_MAIN();
