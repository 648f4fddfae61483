// SPDX-License-Identifier: MIT
// SyntheticCamera: the bench's camera. It renders the platform -- the AprilTag on its white plate,
// the bar and the A-frame as simple shapes -- into an 8-bit grayscale image of the calibrated size,
// from the TRUE camera pose and the TRUE tag pose in the world, so that the real detector runs on
// real pixels. The same CameraCalibration (same file) describes the synthetic and the real camera.
// Image model, in order: ray casting through the calibrated lens (plumb-bob distortion, OpenCV
// pixel convention) with 16 N-rooks sub-samples on every pixel that an edge crosses (area
// coverage of the piecewise-constant tag cells to ~1/16 px), optional motion blur (average of
// sub-frames over the exposure, from the given velocities), Gaussian optical blur, exposure
// (gain * radiance + offset, gain may drift with time), Gaussian sensor noise, quantisation.
// Geometric mode: project_corners() gives the tag corners with pixel noise, without rendering,
// for fast Monte Carlo runs (the detector's pose code can consume them, see docs/perception.md).
// Determinism: noise is seeded from (effects.seed, t_us), so a frame depends only on its inputs.
// Buffers: each camera object keeps its frame buffers (radiance, exposure, noise) and reuses them
// from frame to frame, so rendering allocates nothing after the first frame (render_into() also
// reuses the caller's output); hence one camera object renders on one thread at a time. A copy
// of the camera has buffers of its own.
// Frames: world NED; camera OpenCV (x right, y down, z forward); tag frame T as in tag_pose.hpp
// (x right, y down the printed tag, z into it), origin at the tag centre.
// Errors: bad configuration returns CameraError; render() never throws (poses behind the camera
// simply give a frame without the platform).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "airdock/expected.hpp"
#include "airdock/perception/calibration.hpp"
#include "airdock/perception/tag_detector.hpp"
#include "airdock/time.hpp"

namespace airdock::camera {

namespace detail {
struct Scene;
}
struct SyntheticCameraState;

using perception::CameraCalibration;
using perception::RigidPose;

// The platform as the camera sees it, all in the tag frame T (metres).
struct PlatformGeometry {
  std::string family = "tag36h11";
  int tag_id = 0;
  double tag_size_m = 0.30;    // black border edge (8 cells of tag36h11), detector tag_size_m
  int extra_margin_cells = 1;  // white plate beyond the family bitmap's own white ring
  Eigen::Vector3d bar_centre_T{0.0, 0.2, 0.0};  // detector bar_offset_T
  Eigen::Vector3d bar_axis_T{1.0, 0.0, 0.0};    // along the bar
  double bar_length_m = 0.5;
  double bar_width_m = 0.02;  // square section
  bool draw_bar = true;
  bool draw_a_frame = true;       // two legs from the bar ends up to a hanger point
  double a_frame_height_m = 0.6;  // hanger above the bar (along -y_T)
  double a_frame_leg_width_m = 0.015;
  double a_frame_depth_m = 0.03;  // legs run this far behind the plate (+z_T): no occlusion
};

struct ImageEffects {
  double blur_sigma_px = 0.6;         // Gaussian optical blur; 0 = none
  double noise_sigma = 2.0;           // grey levels (of 255); 0 = none
  double gain = 1.0;                  // exposure gain on radiance
  double gain_drift_amplitude = 0.0;  // relative gain oscillation amplitude
  double gain_drift_period_s = 10.0;
  double offset = 0.0;            // grey levels
  double exposure_s = 0.004;      // shutter time, used by motion blur
  int motion_blur_subframes = 0;  // 0 or 1 = no motion blur; >= 2 sub-frames over the exposure
  double tag_black = 25.0;        // radiances (grey levels at gain 1)
  double tag_white = 215.0;
  double bar_grey = 70.0;
  double frame_grey = 95.0;
  double sky_top = 185.0;  // background gradient, top to bottom of the image
  double sky_bottom = 140.0;
  int clutter_rectangles = 0;  // random background rectangles (deterministic from seed)
  int supersample = 4;         // per-axis sub-samples on edge pixels
  std::uint64_t seed = 1;
};

// Linear and angular velocity of the camera or of the tag in the world, for motion blur.
struct Twist {
  Eigen::Vector3d v_W_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_W_radps = Eigen::Vector3d::Zero();
};

struct GeometricObservation {
  bool in_view = false;  // all four corners inside the image and in front of the camera
  std::array<Eigen::Vector2d, 4> corners_px{};  // distorted, OpenCV convention, tag corner order
  std::array<Eigen::Vector2d, 4> corners_true_px{};  // same without noise
};

enum class CameraError { kBadCalibration, kUnknownFamily, kBadTagId, kBadGeometry, kBadEffects };
const char* to_string(CameraError e);

class SyntheticCamera {
 public:
  static Expected<SyntheticCamera, CameraError> create(const CameraCalibration& calibration,
                                                       const PlatformGeometry& geometry,
                                                       const ImageEffects& effects);
  SyntheticCamera() = default;

  // Renders the frame exposed around t_us (CV_8UC1, calibration size).
  // camera_W_C: R_W_C and the camera centre; tag_W_T: R_W_T and the tag centre.
  [[nodiscard]] cv::Mat render(const RigidPose& camera_W_C, const RigidPose& tag_W_T,
                               micros_t t_us) const;
  // Same with motion blur over the exposure (needs effects.motion_blur_subframes >= 2).
  [[nodiscard]] cv::Mat render(const RigidPose& camera_W_C, const Twist& camera_twist,
                               const RigidPose& tag_W_T, const Twist& tag_twist,
                               micros_t t_us) const;
  // The same into `out` (reallocated only when not CV_8UC1 of the calibration size): a trial that
  // keeps one frame and renders into it allocates no image memory per frame.
  void render_into(cv::Mat& out, const RigidPose& camera_W_C, const RigidPose& tag_W_T,
                   micros_t t_us) const;
  void render_into(cv::Mat& out, const RigidPose& camera_W_C, const Twist& camera_twist,
                   const RigidPose& tag_W_T, const Twist& tag_twist, micros_t t_us) const;
  // Geometric mode: corners with isotropic Gaussian pixel noise sigma_px (seeded by seed, t_us).
  [[nodiscard]] GeometricObservation project_corners(const RigidPose& camera_W_C,
                                                     const RigidPose& tag_W_T, micros_t t_us,
                                                     double sigma_px) const;
  // Tag-free background with clutter only (for false-detection tests).
  [[nodiscard]] cv::Mat render_background(micros_t t_us) const;

  [[nodiscard]] const CameraCalibration& calibration() const { return calib_; }
  [[nodiscard]] const PlatformGeometry& geometry() const { return geom_; }
  [[nodiscard]] const ImageEffects& effects() const { return fx_; }
  // Mutable for gain, noise, exposure and motion blur; blur_sigma_px and the background
  // (clutter, sky) are fixed at create().
  ImageEffects& effects() { return fx_; }

 private:
  [[nodiscard]] detail::Scene scene(const RigidPose& camera_W_C, const RigidPose& tag_W_T) const;
  // The scene's radiance (CV_32FC1) into buffers_.radiance.
  void radiance(const RigidPose& camera_W_C, const RigidPose& tag_W_T) const;
  // Exposure, noise and quantisation of a radiance image into out (CV_8UC1).
  void finish(const cv::Mat& radiance_img, micros_t t_us, cv::Mat& out) const;

  // Frame buffers reused by every render of this object; a copy starts with empty ones (so
  // copies never share them).
  struct FrameBuffers {
    cv::Mat radiance, region, exposed, noise, accumulated;  // CV_32FC1
    FrameBuffers() = default;
    FrameBuffers(const FrameBuffers&) {}
    FrameBuffers& operator=(const FrameBuffers&) { return *this; }
  };

  CameraCalibration calib_;
  PlatformGeometry geom_;
  ImageEffects fx_;
  std::vector<std::uint8_t> cells_;  // plate bitmap, row-major (1 = white), plate_cells^2
  int plate_cells_ = 0;
  double cell_m_ = 0.0;
  // Rays through the lens and the background, immutable, shared by copies of the camera.
  std::shared_ptr<const SyntheticCameraState> state_;
  mutable FrameBuffers buffers_;
};

// Non-owning view of a CV_8UC1 matrix for the detector.
perception::ImageView view_of(const cv::Mat& gray);

// Documented defaults (docs/perception.md): the follower's camera and mount.
// 1280x720, fx = fy = 640 px (HFOV 90 deg, VFOV 58.7 deg), mild barrel distortion, mounted 0.12 m
// ahead of the body origin and pitched up 24 deg, so that an upright 0.30 m tag 0.2 m above the
// bar stays fully in view from 8 m until the gate is within 0.5 m of the bar in a level approach
// (asserted in synthetic_camera_test; the gate is assumed 0.15 m above the body origin).
CameraCalibration default_calibration();
PlatformGeometry default_geometry();
// The detector configuration that matches a platform geometry.
perception::DetectorConfig detector_config_for(const PlatformGeometry& g);

// A standard upright tag facing the -x_W direction is R_W_T = [y_W z_W x_W] (x_T east, y_T down,
// z_T north); upright_tag_pose() builds the upright pose for a tag whose normal (out of the print,
// i.e. -z_T) points along the horizontal direction `facing_W`.
RigidPose upright_tag_pose(const Eigen::Vector3d& centre_W, const Eigen::Vector3d& facing_W);

}  // namespace airdock::camera
