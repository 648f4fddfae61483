// SPDX-License-Identifier: MIT
// airdock::bench realistic sensors (docs/bench.md §Realistic sensors): the `sensors: realistic`
// profile (scenario key, or `dock_bench --sensors realistic`, on in the field campaign).
//   apply_realistic_sensors(s, rng): draws the world's sensor parameters of one trial around
//     their nominal values and switches the realistic errors on (RTK float episodes and false
//     fixes lasting seconds, reported accuracy that is not the true error, dropouts of the
//     follower's receiver too, clock offsets of the IMU and GNSS stamps, the gyro's bias and
//     noise in the autopilot's attitude, UVC frame stamps with a bias and jitter, a rolling
//     shutter). Each value's source is beside it in realism.cpp and in the docs' table.
//   camera_realism(s): the image side of the profile for the rendered camera (lens distortion,
//     motion blur, a backlit sky under auto exposure, MJPG quality) and the world camera's lens.
// A nominal scenario is returned unchanged (its meaning is today's). Deterministic per Rng.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "airdock/bench/scenario.hpp"
#include "airdock/camera/synthetic_camera.hpp"
#include "airdock/perception/calibration.hpp"
#include "airdock/world/rng.hpp"

namespace airdock::bench {

void apply_realistic_sensors(Scenario& s, world::Rng rng);

struct CameraRealism {
  bool enabled = false;
  std::array<double, 5> dist{};  // the lens (k1 k2 p1 p2 k3) of the world camera
  camera::ImageEffects effects;  // rendered: blur, exposure, sky, motion blur
  int mjpg_quality = 0;          // 0: raw frames; else the UVC camera's MJPG quality (1-100)
};
CameraRealism camera_realism(const Scenario& s, world::Rng rng);

// The camera the world renders with: the bench's mount, with the realistic lens when enabled.
perception::CameraCalibration world_calibration(const CameraRealism& cr);

}  // namespace airdock::bench

namespace airdock::bench {
// The UVC camera's MJPG stream as the onboard side decodes it: the frame JPEG-encoded at
// `quality` and decoded again (OpenCV imgcodecs, libjpeg), in place. The JPEG bytes and the
// decoded frame are kept between calls, and the decoded frame is swapped into `gray`: a trial's
// frames of one size reuse the same two images (no image allocation per frame; OpenCV's codec
// objects are still made per call). quality <= 0, or a frame the codec refuses: `gray` unchanged.
class MjpgRoundtrip {
 public:
  void apply(cv::Mat& gray, int quality);

 private:
  std::vector<std::uint8_t> jpeg_;
  cv::Mat decoded_;
};
// Geometric mode with a rolling shutter: each corner seen at its row's time, t + (v / rows -
// 1/2) * readout_s (rows exposed top to bottom around the frame's mid-exposure time), from the
// camera's and the tag's twists. readout_s = 0: project_corners() itself.
camera::GeometricObservation rolling_shutter_corners(const camera::SyntheticCamera& cam,
                                                     const perception::RigidPose& camera_W_C,
                                                     const camera::Twist& cam_twist,
                                                     const perception::RigidPose& tag_W_T,
                                                     const camera::Twist& tag_twist, micros_t t_us,
                                                     double sigma_px, double readout_s);
}  // namespace airdock::bench
