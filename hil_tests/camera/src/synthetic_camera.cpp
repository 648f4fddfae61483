// SPDX-License-Identifier: MIT
#include "airdock/camera/synthetic_camera.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "airdock/perception/tag_family.hpp"
#include "raycast.hpp"

namespace airdock::camera {
namespace {

std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
  // splitmix64 of the pair: decorrelated seeds for neighbouring timestamps.
  std::uint64_t z = a * 0x9E3779B97F4A7C15ULL + b + 0x632BE59BD9B4E019ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

cv::Mat background(const CameraCalibration& c, const ImageEffects& fx) {
  cv::Mat bg(c.height_px, c.width_px, CV_32FC1);
  for (int v = 0; v < c.height_px; ++v) {
    const double a = c.height_px > 1 ? static_cast<double>(v) / (c.height_px - 1) : 0.0;
    bg.row(v).setTo(static_cast<float>(fx.sky_top + a * (fx.sky_bottom - fx.sky_top)));
  }
  if (fx.clutter_rectangles > 0) {
    cv::RNG rng(mix(fx.seed, 0xC1u));
    for (int k = 0; k < fx.clutter_rectangles; ++k) {
      const cv::Point2f centre(rng.uniform(0.0F, static_cast<float>(c.width_px)),
                               rng.uniform(0.0F, static_cast<float>(c.height_px)));
      const float side = rng.uniform(8.0F, 0.25F * static_cast<float>(c.height_px));
      const cv::RotatedRect rr(centre, cv::Size2f(side, side * rng.uniform(0.3F, 1.5F)),
                               rng.uniform(0.0F, 180.0F));
      cv::Point2f p[4];
      rr.points(p);
      std::vector<cv::Point> q;
      for (const auto& pt : p) q.emplace_back(cvRound(pt.x * 16.0F), cvRound(pt.y * 16.0F));
      // Dark and light boxes, some with a second box inside (quad-like structure on purpose).
      const double value = rng.uniform(10.0, 240.0);
      cv::fillConvexPoly(bg, q, cv::Scalar(value), cv::LINE_AA, 4);
      if (rng.uniform(0, 2) == 1) {
        const cv::RotatedRect inner(centre, cv::Size2f(rr.size.width * 0.5F, rr.size.height * 0.5F),
                                    rr.angle);
        inner.points(p);
        q.clear();
        for (const auto& pt : p) q.emplace_back(cvRound(pt.x * 16.0F), cvRound(pt.y * 16.0F));
        cv::fillConvexPoly(bg, q, cv::Scalar(255.0 - value), cv::LINE_AA, 4);
      }
    }
  }
  return bg;
}

}  // namespace

const char* to_string(CameraError e) {
  switch (e) {
    case CameraError::kBadCalibration:
      return "invalid camera calibration";
    case CameraError::kUnknownFamily:
      return "unknown tag family";
    case CameraError::kBadTagId:
      return "tag id not in the family";
    case CameraError::kBadGeometry:
      return "bad platform geometry";
    case CameraError::kBadEffects:
      return "bad image effects";
  }
  return "unknown camera error";
}

struct SyntheticCameraState {
  std::shared_ptr<const detail::Rays> rays;
  cv::Mat sharp_background;  // CV_32FC1 radiance
  cv::Mat background;        // the same, blurred like the scene
};

Expected<SyntheticCamera, CameraError> SyntheticCamera::create(const CameraCalibration& calibration,
                                                               const PlatformGeometry& geometry,
                                                               const ImageEffects& effects) {
  if (!perception::validate(calibration)) return unexpected(CameraError::kBadCalibration);
  const auto bitmap = perception::tag_bitmap(geometry.family, geometry.tag_id);
  if (!bitmap) {
    return unexpected(bitmap.error() == perception::TagFamilyError::kUnknownFamily
                          ? CameraError::kUnknownFamily
                          : CameraError::kBadTagId);
  }
  if (!(geometry.tag_size_m > 0.0) || geometry.extra_margin_cells < 0 ||
      geometry.extra_margin_cells > 10 || !(geometry.bar_length_m > 0.0) ||
      !(geometry.bar_width_m > 0.0) || !(geometry.bar_axis_T.norm() > 0.5) ||
      !geometry.bar_centre_T.allFinite() || !(geometry.a_frame_leg_width_m > 0.0) ||
      !(geometry.a_frame_height_m > 0.0)) {
    return unexpected(CameraError::kBadGeometry);
  }
  if (effects.blur_sigma_px < 0.0 || effects.blur_sigma_px > 20.0 || effects.noise_sigma < 0.0 ||
      !(effects.gain > 0.0) || effects.supersample < 1 || effects.supersample > 16 ||
      effects.motion_blur_subframes < 0 || effects.motion_blur_subframes > 64 ||
      effects.exposure_s < 0.0 || effects.clutter_rectangles < 0 ||
      !(effects.gain_drift_period_s > 0.0)) {
    return unexpected(CameraError::kBadEffects);
  }
  SyntheticCamera cam;
  cam.calib_ = calibration;
  cam.geom_ = geometry;
  cam.geom_.bar_axis_T.normalize();
  cam.fx_ = effects;
  const int m = geometry.extra_margin_cells;
  cam.plate_cells_ = bitmap->total_width + 2 * m;
  cam.cells_.assign(static_cast<std::size_t>(cam.plate_cells_ * cam.plate_cells_), 1);
  for (int r = 0; r < bitmap->total_width; ++r) {
    for (int c = 0; c < bitmap->total_width; ++c) {
      cam.cells_[static_cast<std::size_t>((r + m) * cam.plate_cells_ + c + m)] =
          bitmap->pixels[static_cast<std::size_t>(r * bitmap->total_width + c)] > 127 ? 1 : 0;
    }
  }
  cam.cell_m_ = geometry.tag_size_m / bitmap->width_at_border;
  auto state = std::make_shared<SyntheticCameraState>();  // shared by copies
  state->rays = std::make_shared<const detail::Rays>(calibration);
  state->sharp_background = background(calibration, effects);
  state->background = state->sharp_background.clone();
  if (effects.blur_sigma_px > 0.0) {
    cv::GaussianBlur(state->sharp_background, state->background, cv::Size(0, 0),
                     effects.blur_sigma_px);
  }
  cam.state_ = state;
  return cam;
}

detail::Scene SyntheticCamera::scene(const RigidPose& camera_W_C, const RigidPose& tag_W_T) const {
  detail::Scene s;
  const Eigen::Matrix3d R_C_T = camera_W_C.R.transpose() * tag_W_T.R;
  const Eigen::Vector3d o_C = camera_W_C.R.transpose() * (tag_W_T.p - camera_W_C.p);
  detail::Pattern plate;
  plate.o = o_C;
  plate.ex = R_C_T.col(0);
  plate.ey = R_C_T.col(1);
  plate.n = R_C_T.col(2);
  plate.cell = cell_m_;
  plate.nx = plate_cells_;
  plate.ny = plate_cells_;
  plate.a0 = -0.5 * plate_cells_ * cell_m_;
  plate.b0 = plate.a0;
  plate.cells = cells_.data();
  plate.black = fx_.tag_black;
  plate.white = fx_.tag_white;
  plate.back = fx_.frame_grey;
  plate.label_base = 0;
  s.patterns.push_back(plate);
  int label = plate_cells_ * plate_cells_ + 1;
  const Eigen::Vector3d axis_T = geom_.bar_axis_T;
  const Eigen::Vector3d z_T = Eigen::Vector3d::UnitZ();
  if (geom_.draw_bar) {
    detail::Box bar;
    bar.c = o_C + R_C_T * geom_.bar_centre_T;
    Eigen::Vector3d a2 = (z_T - z_T.dot(axis_T) * axis_T);
    if (a2.norm() < 1e-6) a2 = Eigen::Vector3d::UnitY();
    a2.normalize();
    Eigen::Matrix3d B_T;
    B_T.col(0) = axis_T;
    B_T.col(1) = a2.cross(axis_T);
    B_T.col(2) = a2;
    bar.B = R_C_T * B_T;
    bar.half =
        Eigen::Vector3d(0.5 * geom_.bar_length_m, 0.5 * geom_.bar_width_m, 0.5 * geom_.bar_width_m);
    bar.shade = fx_.bar_grey;
    bar.label_base = label;
    label += 6;
    s.boxes.push_back(bar);
  }
  if (geom_.draw_a_frame) {
    const Eigen::Vector3d back = geom_.a_frame_depth_m * z_T;
    const Eigen::Vector3d hanger =
        geom_.bar_centre_T - geom_.a_frame_height_m * Eigen::Vector3d::UnitY() + back;
    for (double side : {-1.0, 1.0}) {
      const Eigen::Vector3d foot =
          geom_.bar_centre_T + side * 0.5 * geom_.bar_length_m * axis_T + back;
      const Eigen::Vector3d d = hanger - foot;
      Eigen::Matrix3d B_T;
      B_T.col(0) = d.normalized();
      B_T.col(2) = z_T;
      B_T.col(1) = B_T.col(2).cross(B_T.col(0)).normalized();
      B_T.col(2) = B_T.col(0).cross(B_T.col(1));
      detail::Box leg;
      leg.c = o_C + R_C_T * (0.5 * (foot + hanger));
      leg.B = R_C_T * B_T;
      leg.half = Eigen::Vector3d(0.5 * d.norm(), 0.5 * geom_.a_frame_leg_width_m,
                                 0.5 * geom_.a_frame_leg_width_m);
      leg.shade = fx_.frame_grey;
      leg.label_base = label;
      label += 6;
      s.boxes.push_back(leg);
    }
  }
  return s;
}

void SyntheticCamera::radiance(const RigidPose& camera_W_C, const RigidPose& tag_W_T) const {
  // Into the object's buffer: copyTo() reuses its memory (no allocation, no page faults).
  cv::Mat& img = buffers_.radiance;
  state_->background.copyTo(img);
  detail::Scene s = scene(camera_W_C, tag_W_T);
  const cv::Rect roi = detail::finish_scene(s, calib_);
  if (roi.area() <= 0) return;
  // Paint on the sharp background around the objects, blur that region (plus the kernel radius)
  // and put it into the pre-blurred background: the blur costs the region, not the frame.
  const int k = fx_.blur_sigma_px > 0.0 ? static_cast<int>(std::ceil(4.0 * fx_.blur_sigma_px)) : 0;
  const cv::Rect pad = cv::Rect(roi.x - k, roi.y - k, roi.width + 2 * k, roi.height + 2 * k) &
                       cv::Rect(0, 0, img.cols, img.rows);
  cv::Mat& region = buffers_.region;
  state_->sharp_background(pad).copyTo(region);
  detail::cast(s, *state_->rays, roi, fx_.supersample, region, pad.tl());
  if (k > 0) {
    cv::GaussianBlur(region, region, cv::Size(0, 0), fx_.blur_sigma_px, 0.0, cv::BORDER_REPLICATE);
  }
  region.copyTo(img(pad));
}

void SyntheticCamera::finish(const cv::Mat& radiance_img, micros_t t_us, cv::Mat& out) const {
  const double t_s = to_seconds(t_us);
  const double gain = fx_.gain * (1.0 + fx_.gain_drift_amplitude *
                                            std::sin(2.0 * M_PI * t_s / fx_.gain_drift_period_s));
  // The same OpenCV operations as ever, on reused buffers: the frames are bit-identical.
  cv::Mat& f = buffers_.exposed;
  radiance_img.convertTo(f, CV_32FC1, gain, fx_.offset);
  if (fx_.noise_sigma > 0.0) {
    cv::Mat& n = buffers_.noise;
    n.create(f.size(), CV_32FC1);
    cv::RNG rng(mix(fx_.seed, static_cast<std::uint64_t>(t_us)));
    rng.fill(n, cv::RNG::NORMAL, 0.0, fx_.noise_sigma);
    f += n;
  }
  f.convertTo(out, CV_8UC1);  // rounds and saturates: the ADC
}

void SyntheticCamera::render_into(cv::Mat& out, const RigidPose& camera_W_C,
                                  const RigidPose& tag_W_T, micros_t t_us) const {
  if (!state_) {
    out.release();
    return;
  }
  radiance(camera_W_C, tag_W_T);
  finish(buffers_.radiance, t_us, out);
}

void SyntheticCamera::render_into(cv::Mat& out, const RigidPose& camera_W_C,
                                  const Twist& camera_twist, const RigidPose& tag_W_T,
                                  const Twist& tag_twist, micros_t t_us) const {
  if (!state_) {
    out.release();
    return;
  }
  const int n = fx_.motion_blur_subframes;
  if (n < 2 || !(fx_.exposure_s > 0.0)) {
    render_into(out, camera_W_C, tag_W_T, t_us);
    return;
  }
  cv::Mat& acc = buffers_.accumulated;
  acc.create(calib_.height_px, calib_.width_px, CV_32FC1);
  acc.setTo(0.0);
  for (int k = 0; k < n; ++k) {
    // Sub-frames evenly over the exposure centred on t (box shutter).
    const double tau = fx_.exposure_s * ((k + 0.5) / n - 0.5);
    RigidPose c = camera_W_C;
    c.p += tau * camera_twist.v_W_mps;
    c.R = exp_so3(tau * camera_twist.w_W_radps) * c.R;
    RigidPose g = tag_W_T;
    g.p += tau * tag_twist.v_W_mps;
    g.R = exp_so3(tau * tag_twist.w_W_radps) * g.R;
    radiance(c, g);
    acc += buffers_.radiance;
  }
  acc /= n;
  finish(acc, t_us, out);
}

cv::Mat SyntheticCamera::render(const RigidPose& camera_W_C, const RigidPose& tag_W_T,
                                micros_t t_us) const {
  cv::Mat out;
  render_into(out, camera_W_C, tag_W_T, t_us);
  return out;
}

cv::Mat SyntheticCamera::render(const RigidPose& camera_W_C, const Twist& camera_twist,
                                const RigidPose& tag_W_T, const Twist& tag_twist,
                                micros_t t_us) const {
  cv::Mat out;
  render_into(out, camera_W_C, camera_twist, tag_W_T, tag_twist, t_us);
  return out;
}

cv::Mat SyntheticCamera::render_background(micros_t t_us) const {
  if (!state_) return {};
  cv::Mat out;
  finish(state_->background, t_us, out);
  return out;
}

GeometricObservation SyntheticCamera::project_corners(const RigidPose& camera_W_C,
                                                      const RigidPose& tag_W_T, micros_t t_us,
                                                      double sigma_px) const {
  GeometricObservation obs;
  const Eigen::Matrix3d R_C_T = camera_W_C.R.transpose() * tag_W_T.R;
  const Eigen::Vector3d o_C = camera_W_C.R.transpose() * (tag_W_T.p - camera_W_C.p);
  const double h = 0.5 * geom_.tag_size_m;
  const Eigen::Vector3d obj[4] = {{-h, h, 0.0}, {h, h, 0.0}, {h, -h, 0.0}, {-h, -h, 0.0}};
  cv::RNG rng(mix(fx_.seed ^ 0x5EEDu, static_cast<std::uint64_t>(t_us)));
  obs.in_view = true;
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector3d p = o_C + R_C_T * obj[i];
    const Eigen::Vector2d px = perception::project(calib_, p);
    obs.corners_true_px[i] = px;
    obs.corners_px[i] = px + Eigen::Vector2d(rng.gaussian(sigma_px), rng.gaussian(sigma_px));
    if (!px.allFinite() || px.x() < -0.5 || px.y() < -0.5 || px.x() > calib_.width_px - 0.5 ||
        px.y() > calib_.height_px - 0.5) {
      obs.in_view = false;
    }
  }
  // The printed side must face the camera.
  if (!(R_C_T.col(2).dot(o_C) > 0.0)) obs.in_view = false;
  return obs;
}

perception::ImageView view_of(const cv::Mat& gray) {
  perception::ImageView v;
  if (gray.empty() || gray.type() != CV_8UC1) return v;
  v.data = gray.data;
  v.width = gray.cols;
  v.height = gray.rows;
  v.stride_bytes = static_cast<int>(gray.step[0]);
  return v;
}

CameraCalibration default_calibration() {
  CameraCalibration c;
  c.width_px = 1280;
  c.height_px = 720;
  c.fx_px = 640.0;
  c.fy_px = 640.0;
  c.cx_px = 639.5;
  c.cy_px = 359.5;
  c.dist = {-0.05, 0.01, 0.0, 0.0, 0.0};
  // Camera z (optical axis) = body forward pitched up 24 deg; x_C = body right; y_C = z_C x x_C.
  const double p = 24.0 * M_PI / 180.0;
  const Eigen::Vector3d z_C(std::cos(p), 0.0, -std::sin(p));
  const Eigen::Vector3d x_C(0.0, 1.0, 0.0);
  c.R_F_C.col(0) = x_C;
  c.R_F_C.col(1) = z_C.cross(x_C);
  c.R_F_C.col(2) = z_C;
  c.t_F_C = Eigen::Vector3d(0.12, 0.0, 0.0);
  return c;
}

PlatformGeometry default_geometry() {
  return PlatformGeometry{};
}

perception::DetectorConfig detector_config_for(const PlatformGeometry& g) {
  perception::DetectorConfig d;
  d.family = g.family;
  d.accepted_ids = {g.tag_id};
  d.tag_size_m = g.tag_size_m;
  d.bar_offset_T = g.bar_centre_T;
  return d;
}

RigidPose upright_tag_pose(const Eigen::Vector3d& centre_W, const Eigen::Vector3d& facing_W) {
  Eigen::Vector3d f(facing_W.x(), facing_W.y(), 0.0);
  if (f.norm() < 1e-9) f = -Eigen::Vector3d::UnitX();
  f.normalize();
  RigidPose t;
  const Eigen::Vector3d z_T = -f;
  const Eigen::Vector3d y_T = Eigen::Vector3d::UnitZ();  // NED down
  t.R.col(0) = y_T.cross(z_T);
  t.R.col(1) = y_T;
  t.R.col(2) = z_T;
  t.p = centre_W;
  return t;
}

}  // namespace airdock::camera
