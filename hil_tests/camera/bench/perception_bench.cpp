// SPDX-License-Identifier: MIT
// Google Benchmark of the per-frame perception pipeline (detection + corner refinement + pose +
// world transform) on rendered frames: full-frame apriltag search (decimate 2, 1 thread) against
// the tracked ROI pipeline, at 640x480 (f = 600 px) and 1280x720 (f = 1000 px), the cameras of
// measured-baselines.md section 2. Also the synthetic camera's render cost for the bench.
// Frames: a 0.30 m tag 2.5-3.5 m away (64-120 px), drifting across the image, 16-frame sequence.
#include <array>
#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>
#include <Eigen/Geometry>

#include "airdock/camera/synthetic_camera.hpp"
#include "airdock/perception/tag_detector.hpp"

namespace ac = airdock::camera;
namespace ap = airdock::perception;

namespace {

struct Sequence {
  ap::CameraCalibration calib;
  ap::RigidPose cam;
  std::vector<cv::Mat> frames;
  std::vector<airdock::micros_t> t_us;
  std::vector<std::array<Eigen::Vector2d, 4>> truth;  // corners, OpenCV convention
};

ap::RigidPose camera_north() {
  ap::RigidPose c;
  c.R.col(0) = Eigen::Vector3d::UnitY();
  c.R.col(1) = Eigen::Vector3d::UnitZ();
  c.R.col(2) = Eigen::Vector3d::UnitX();
  return c;
}

ap::RigidPose tag_at(int k) {
  const double s = k / 16.0;
  ap::RigidPose t = ac::upright_tag_pose(
      Eigen::Vector3d(3.5 - 1.0 * s, -0.6 + 1.2 * s, -0.3 + 0.4 * s), {-1.0, 0.3, 0.0});
  return t;
}

const Sequence& sequence(int width) {
  static Sequence vga;
  static Sequence hd;
  Sequence& s = width == 640 ? vga : hd;
  if (!s.frames.empty()) return s;
  s.calib = width == 640 ? ap::pinhole(640, 480, 2.0 * std::atan(320.0 / 600.0))
                         : ap::pinhole(1280, 720, 2.0 * std::atan(640.0 / 1000.0));
  s.cam = camera_north();
  ac::ImageEffects fx;
  fx.blur_sigma_px = 0.8;
  fx.noise_sigma = 3.0;
  fx.clutter_rectangles = 12;
  auto cam = ac::SyntheticCamera::create(s.calib, ac::default_geometry(), fx);
  for (int k = 0; k < 16; ++k) {
    s.t_us.push_back(k * 33'333);
    s.frames.push_back(cam->render(s.cam, tag_at(k), s.t_us.back()));
    s.truth.push_back(cam->project_corners(s.cam, tag_at(k), 0, 0.0).corners_true_px);
  }
  return s;
}

void run(benchmark::State& state, bool tracking) {
  const Sequence& s = sequence(static_cast<int>(state.range(0)));
  ap::DetectorConfig cfg = ac::detector_config_for(ac::default_geometry());
  cfg.tracking = tracking;
  cfg.threads = 1;
  auto det = ap::TagDetector::create(cfg, s.calib);
  std::size_t k = 0;
  std::size_t step = 0;
  std::size_t detected = 0;
  std::size_t roi = 0;
  double err2 = 0.0;
  std::size_t corners = 0;
  airdock::micros_t t = 0;
  // Acquire once before timing: the tracked figure is the steady state.
  (void)(*det)->detect(ac::view_of(s.frames[0]), t, s.cam);
  for (auto _ : state) {
    // Ping-pong through the sequence: the tag never jumps, as in a real stream.
    ++step;
    const std::size_t n = s.frames.size();
    const std::size_t m = step % (2 * n - 2);
    k = m < n ? m : 2 * n - 2 - m;
    t += 33'333;
    const auto res = (*det)->detect(ac::view_of(s.frames[k]), t, s.cam);
    detected += res->detections.size();
    for (const auto& d : res->detections) {
      for (std::size_t i = 0; i < 4; ++i) err2 += (d.corners_px[i] - s.truth[k][i]).squaredNorm();
      corners += 4;
    }
    roi += res->mode == ap::SearchMode::kRoi ? 1 : 0;
    benchmark::DoNotOptimize(res);
  }
  state.counters["detected"] =
      benchmark::Counter(static_cast<double>(detected), benchmark::Counter::kAvgIterations);
  state.counters["corner_rms_px"] = corners > 0 ? std::sqrt(err2 / corners) : -1.0;
  state.counters["roi"] =
      benchmark::Counter(static_cast<double>(roi), benchmark::Counter::kAvgIterations);
}

void BM_FullFrame(benchmark::State& state) {
  run(state, false);
}
void BM_Tracked(benchmark::State& state) {
  run(state, true);
}

void BM_Render(benchmark::State& state) {
  const Sequence& s = sequence(static_cast<int>(state.range(0)));
  ac::ImageEffects fx;
  fx.blur_sigma_px = 0.8;
  fx.noise_sigma = 3.0;
  auto cam = ac::SyntheticCamera::create(s.calib, ac::default_geometry(), fx);
  int k = 0;
  for (auto _ : state) {
    k = (k + 1) % 16;
    benchmark::DoNotOptimize(cam->render(s.cam, tag_at(k), k));
  }
}

void BM_GeometricMode(benchmark::State& state) {
  const Sequence& s = sequence(640);
  auto cam = ac::SyntheticCamera::create(s.calib, ac::default_geometry(), {});
  int k = 0;
  for (auto _ : state) {
    k = (k + 1) % 16;
    benchmark::DoNotOptimize(cam->project_corners(s.cam, tag_at(k), k, 0.2));
  }
}

}  // namespace

BENCHMARK(BM_FullFrame)->Arg(640)->Arg(1280)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Tracked)->Arg(640)->Arg(1280)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Render)->Arg(640)->Arg(1280)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GeometricMode)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
