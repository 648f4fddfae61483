// SPDX-License-Identifier: MIT
#include "airdock/perception/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include <Eigen/Dense>
#include <opencv2/core.hpp>

namespace airdock::perception {
namespace {

bool finite_all(const cv::Mat& m) {
  return cv::checkRange(m, true, nullptr, -1e12, 1e12);
}

// FileStorage throws cv::Exception on malformed input; nothing may escape this module.
Expected<CameraCalibration, CalibrationError> read_storage(cv::FileStorage& fs) {
  CameraCalibration c;
  try {
    const cv::FileNode w = fs["image_width"];
    const cv::FileNode h = fs["image_height"];
    const cv::FileNode k = fs["camera_matrix"];
    const cv::FileNode d = fs["distortion_coefficients"];
    if (w.empty() || h.empty() || k.empty() || d.empty()) {
      return unexpected(CalibrationError::kMissingField);
    }
    if (!w.isInt() || !h.isInt()) return unexpected(CalibrationError::kBadDimensions);
    c.width_px = static_cast<int>(w);
    c.height_px = static_cast<int>(h);
    cv::Mat km;
    cv::Mat dm;
    k >> km;
    d >> dm;
    if (km.rows != 3 || km.cols != 3) return unexpected(CalibrationError::kBadIntrinsics);
    km.convertTo(km, CV_64F);
    if (!finite_all(km)) return unexpected(CalibrationError::kBadIntrinsics);
    c.fx_px = km.at<double>(0, 0);
    c.fy_px = km.at<double>(1, 1);
    c.cx_px = km.at<double>(0, 2);
    c.cy_px = km.at<double>(1, 2);
    if (dm.empty()) return unexpected(CalibrationError::kBadDistortion);
    dm = dm.reshape(1, static_cast<int>(dm.total()));
    dm.convertTo(dm, CV_64F);
    if ((dm.rows != 4 && dm.rows != 5) || !finite_all(dm)) {
      return unexpected(CalibrationError::kBadDistortion);
    }
    for (int i = 0; i < dm.rows; ++i) c.dist[static_cast<std::size_t>(i)] = dm.at<double>(i);
    const cv::FileNode r = fs["R_F_C"];
    const cv::FileNode t = fs["t_F_C"];
    if (!r.empty() || !t.empty()) {
      if (r.empty() || t.empty()) return unexpected(CalibrationError::kMissingField);
      cv::Mat rm;
      cv::Mat tm;
      r >> rm;
      t >> tm;
      if (rm.rows != 3 || rm.cols != 3 || tm.total() != 3) {
        return unexpected(CalibrationError::kBadExtrinsics);
      }
      rm.convertTo(rm, CV_64F);
      tm = tm.reshape(1, 3);
      tm.convertTo(tm, CV_64F);
      if (!finite_all(rm) || !finite_all(tm)) return unexpected(CalibrationError::kBadExtrinsics);
      for (int i = 0; i < 3; ++i) {
        c.t_F_C(i) = tm.at<double>(i);
        for (int j = 0; j < 3; ++j) c.R_F_C(i, j) = rm.at<double>(i, j);
      }
    }
    const cv::FileNode e = fs["avg_reprojection_error"];
    if (!e.empty() && e.isReal()) c.reprojection_rms_px = static_cast<double>(e);
  } catch (const cv::Exception&) {
    return unexpected(CalibrationError::kParseError);
  }
  return validate(c);
}

}  // namespace

const char* to_string(CalibrationError e) {
  switch (e) {
    case CalibrationError::kFileNotFound:
      return "calibration file not found";
    case CalibrationError::kParseError:
      return "calibration file is not a FileStorage document";
    case CalibrationError::kMissingField:
      return "calibration file lacks a required field";
    case CalibrationError::kBadDimensions:
      return "bad image dimensions";
    case CalibrationError::kBadIntrinsics:
      return "bad camera matrix";
    case CalibrationError::kBadDistortion:
      return "bad distortion coefficients";
    case CalibrationError::kBadExtrinsics:
      return "bad extrinsics R_F_C / t_F_C";
    case CalibrationError::kWriteFailed:
      return "could not write calibration file";
  }
  return "unknown calibration error";
}

Expected<CameraCalibration, CalibrationError> validate(const CameraCalibration& c) {
  if (c.width_px <= 0 || c.height_px <= 0 || c.width_px > 16384 || c.height_px > 16384) {
    return unexpected(CalibrationError::kBadDimensions);
  }
  const bool finite_k = std::isfinite(c.fx_px) && std::isfinite(c.fy_px) &&
                        std::isfinite(c.cx_px) && std::isfinite(c.cy_px);
  if (!finite_k || c.fx_px <= 1.0 || c.fy_px <= 1.0 || c.cx_px < 0.0 || c.cy_px < 0.0 ||
      c.cx_px > c.width_px || c.cy_px > c.height_px) {
    return unexpected(CalibrationError::kBadIntrinsics);
  }
  for (double k : c.dist) {
    if (!std::isfinite(k) || std::abs(k) > 100.0)
      return unexpected(CalibrationError::kBadDistortion);
  }
  if (!c.R_F_C.allFinite() || !c.t_F_C.allFinite()) {
    return unexpected(CalibrationError::kBadExtrinsics);
  }
  const double ortho = (c.R_F_C.transpose() * c.R_F_C - Eigen::Matrix3d::Identity()).norm();
  if (ortho > 1e-6 || std::abs(c.R_F_C.determinant() - 1.0) > 1e-6) {
    return unexpected(CalibrationError::kBadExtrinsics);
  }
  return c;
}

Expected<CameraCalibration, CalibrationError> load_calibration(const std::string& path) {
  {
    std::ifstream probe(path);
    if (!probe.good()) return unexpected(CalibrationError::kFileNotFound);
  }
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ)) return unexpected(CalibrationError::kParseError);
  } catch (const cv::Exception&) {
    return unexpected(CalibrationError::kParseError);
  }
  return read_storage(fs);
}

Expected<CameraCalibration, CalibrationError> parse_calibration(const std::string& yaml_text) {
  if (yaml_text.empty()) return unexpected(CalibrationError::kParseError);
  cv::FileStorage fs;
  try {
    if (!fs.open(yaml_text, cv::FileStorage::READ | cv::FileStorage::MEMORY)) {
      return unexpected(CalibrationError::kParseError);
    }
  } catch (const cv::Exception&) {
    return unexpected(CalibrationError::kParseError);
  }
  return read_storage(fs);
}

std::string to_yaml(const CameraCalibration& c) {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  cv::Mat k =
      (cv::Mat_<double>(3, 3) << c.fx_px, 0.0, c.cx_px, 0.0, c.fy_px, c.cy_px, 0.0, 0.0, 1.0);
  cv::Mat d(5, 1, CV_64F);
  for (int i = 0; i < 5; ++i) d.at<double>(i) = c.dist[static_cast<std::size_t>(i)];
  cv::Mat r(3, 3, CV_64F);
  cv::Mat t(3, 1, CV_64F);
  for (int i = 0; i < 3; ++i) {
    t.at<double>(i) = c.t_F_C(i);
    for (int j = 0; j < 3; ++j) r.at<double>(i, j) = c.R_F_C(i, j);
  }
  fs << "image_width" << c.width_px << "image_height" << c.height_px;
  fs << "camera_matrix" << k << "distortion_coefficients" << d;
  fs << "avg_reprojection_error" << c.reprojection_rms_px;
  fs << "R_F_C" << r << "t_F_C" << t;
  return fs.releaseAndGetString();
}

Expected<void, CalibrationError> save_calibration(const std::string& path,
                                                  const CameraCalibration& c) {
  if (!validate(c)) return unexpected(validate(c).error());
  std::ofstream out(path);
  if (!out.good()) return unexpected(CalibrationError::kWriteFailed);
  out << to_yaml(c);
  out.close();
  if (!out.good()) return unexpected(CalibrationError::kWriteFailed);
  return {};
}

CameraCalibration pinhole(int width_px, int height_px, double hfov_rad) {
  CameraCalibration c;
  c.width_px = width_px;
  c.height_px = height_px;
  c.fx_px = 0.5 * width_px / std::tan(0.5 * hfov_rad);
  c.fy_px = c.fx_px;
  // OpenCV convention: the image centre is at ((W-1)/2, (H-1)/2).
  c.cx_px = 0.5 * (width_px - 1);
  c.cy_px = 0.5 * (height_px - 1);
  return c;
}

Eigen::Vector2d distort_normalized(const CameraCalibration& c, const Eigen::Vector2d& xn) {
  const double x = xn.x();
  const double y = xn.y();
  const double r2 = x * x + y * y;
  const double k1 = c.dist[0], k2 = c.dist[1], p1 = c.dist[2], p2 = c.dist[3], k3 = c.dist[4];
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
  return {c.fx_px * xd + c.cx_px, c.fy_px * yd + c.cy_px};
}

Eigen::Vector2d project(const CameraCalibration& c, const Eigen::Vector3d& p_C) {
  if (!(p_C.z() > 1e-9)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan};
  }
  return distort_normalized(c, {p_C.x() / p_C.z(), p_C.y() / p_C.z()});
}

Eigen::Vector2d undistort_to_normalized(const CameraCalibration& c, const Eigen::Vector2d& px) {
  const double xd = (px.x() - c.cx_px) / c.fx_px;
  const double yd = (px.y() - c.cy_px) / c.fy_px;
  const double k1 = c.dist[0], k2 = c.dist[1], p1 = c.dist[2], p2 = c.dist[3], k3 = c.dist[4];
  double x = xd;
  double y = yd;
  // Fixed-point iteration as in cv::undistortPoints; converges for the mild distortion of
  // calibrated machine-vision lenses. 20 iterations reach < 1e-9 for |k1| < 0.5 in the image.
  for (int it = 0; it < 20; ++it) {
    const double r2 = x * x + y * y;
    const double icdist = 1.0 / (1.0 + r2 * (k1 + r2 * (k2 + r2 * k3)));
    const double dx = 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
    const double dy = p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
    x = (xd - dx) * icdist;
    y = (yd - dy) * icdist;
  }
  return {x, y};
}

RigidPose camera_pose_in_world(const RigidPose& vehicle_W_F, const CameraCalibration& c) {
  RigidPose cam;
  cam.R = vehicle_W_F.R * c.R_F_C;
  cam.p = vehicle_W_F.p + vehicle_W_F.R * c.t_F_C;
  return cam;
}

}  // namespace airdock::perception

namespace airdock::perception {

HorizontalFov horizontal_fov(const CameraCalibration& c) {
  HorizontalFov f;
  const Eigen::Vector2d left = undistort_to_normalized(c, Eigen::Vector2d(-0.5, c.cy_px));
  const Eigen::Vector2d right =
      undistort_to_normalized(c, Eigen::Vector2d(c.width_px - 0.5, c.cy_px));
  f.half_fov_rad = std::min(std::atan(std::abs(left.x())), std::atan(std::abs(right.x())));
  const Eigen::Vector3d z_F = c.R_F_C.col(2);
  f.axis_yaw_B_rad = std::atan2(z_F.y(), z_F.x());
  return f;
}

}  // namespace airdock::perception
