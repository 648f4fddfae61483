// SPDX-License-Identifier: MIT
#include "airdock/perception/calibrate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "airdock/io/gray_image.hpp"

namespace airdock::perception {

const char* to_string(CalibrateError e) {
  switch (e) {
    case CalibrateError::kNoImages:
      return "no readable images";
    case CalibrateError::kTooFewViews:
      return "fewer than 5 images with a detected chessboard";
    case CalibrateError::kSizeMismatch:
      return "images of different sizes";
    case CalibrateError::kSolverFailed:
      return "calibration solver failed";
    case CalibrateError::kTooFewSamples:
      return "fewer than 10 usable detections in the log";
    case CalibrateError::kBadLog:
      return "malformed detection log";
    case CalibrateError::kDegenerate:
      return "motion too small to observe the extrinsics";
  }
  return "unknown calibration error";
}

Expected<IntrinsicsResult, CalibrateError> calibrate_intrinsics(
    const std::vector<GrayImage>& images, const ChessboardSetup& setup) {
  if (images.empty()) return unexpected(CalibrateError::kNoImages);
  const cv::Size pattern(setup.inner_cols, setup.inner_rows);
  std::vector<cv::Point3f> board;
  for (int r = 0; r < setup.inner_rows; ++r) {
    for (int c = 0; c < setup.inner_cols; ++c) {
      board.emplace_back(static_cast<float>(c * setup.square_m),
                         static_cast<float>(r * setup.square_m), 0.0F);
    }
  }
  std::vector<std::vector<cv::Point3f>> obj;
  std::vector<std::vector<cv::Point2f>> img;
  const cv::Size size(images.front().width, images.front().height);
  IntrinsicsResult res;
  res.images_total = static_cast<int>(images.size());
  try {
    for (const GrayImage& g : images) {
      if (g.width != size.width || g.height != size.height ||
          g.pixels.size() !=
              static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height)) {
        return unexpected(CalibrateError::kSizeMismatch);
      }
      const cv::Mat m(g.height, g.width, CV_8UC1, const_cast<unsigned char*>(g.pixels.data()));
      std::vector<cv::Point2f> corners;
      if (!cv::findChessboardCorners(m, pattern, corners,
                                     cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
        continue;
      }
      cv::cornerSubPix(m, corners, cv::Size(5, 5), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
      obj.push_back(board);
      img.push_back(corners);
    }
    res.images_used = static_cast<int>(img.size());
    if (res.images_used < 5) return unexpected(CalibrateError::kTooFewViews);
    cv::Mat K;
    cv::Mat D;
    std::vector<cv::Mat> rv;
    std::vector<cv::Mat> tv;
    const int flags = setup.fix_k3 ? cv::CALIB_FIX_K3 : 0;
    res.rms_px = cv::calibrateCamera(
        obj, img, size, K, D, rv, tv, flags,
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12));
    CameraCalibration& c = res.calibration;
    c.width_px = size.width;
    c.height_px = size.height;
    c.fx_px = K.at<double>(0, 0);
    c.fy_px = K.at<double>(1, 1);
    c.cx_px = K.at<double>(0, 2);
    c.cy_px = K.at<double>(1, 2);
    for (int i = 0; i < 5 && i < static_cast<int>(D.total()); ++i) {
      c.dist[static_cast<std::size_t>(i)] = D.at<double>(i);
    }
    c.reprojection_rms_px = res.rms_px;
    if (!validate(c)) return unexpected(CalibrateError::kSolverFailed);
  } catch (const cv::Exception&) {
    return unexpected(CalibrateError::kSolverFailed);
  }
  return res;
}

Expected<IntrinsicsResult, CalibrateError> calibrate_intrinsics_from_folder(
    const std::string& folder, const ChessboardSetup& setup) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return unexpected(CalibrateError::kNoImages);
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (ext == ".jpg" || ext == ".jpeg" || ext == ".pgm") names.push_back(entry.path().string());
  }
  std::sort(names.begin(), names.end());
  std::vector<GrayImage> images;
  for (const std::string& n : names) {
    auto m = io::image::read_gray_file(n);
    if (!m) continue;  // unreadable or not an 8-bit image: skipped
    GrayImage g;
    g.width = m->width;
    g.height = m->height;
    g.pixels = std::move(m->pixels);
    images.push_back(std::move(g));
  }
  if (images.empty()) return unexpected(CalibrateError::kNoImages);
  return calibrate_intrinsics(images, setup);
}

namespace {

struct Fit {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  bool ok = false;
};

// Weighted orthogonal Procrustes (Kabsch 1976; Umeyama 1991 without scale) over centred points
// b -> a and tag-axis directions u -> v, all with a = R b + t, v = R u.
Fit solve(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
          const std::vector<Eigen::Matrix3d>& Ra, const std::vector<Eigen::Matrix3d>& Rb,
          const std::vector<bool>& use, double w_dir) {
  Fit f;
  Eigen::Vector3d ma = Eigen::Vector3d::Zero();
  Eigen::Vector3d mb = Eigen::Vector3d::Zero();
  int n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!use[i]) continue;
    ma += a[i];
    mb += b[i];
    ++n;
  }
  if (n < 3) return f;
  ma /= n;
  mb /= n;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!use[i]) continue;
    H += (b[i] - mb) * (a[i] - ma).transpose();
    if (w_dir > 0.0) H += w_dir * Rb[i] * Ra[i].transpose();  // sum over the three tag axes
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0) D(2, 2) = -1.0;
  f.R = svd.matrixV() * D * svd.matrixU().transpose();
  // Observability: the second singular value of H must not vanish against the first.
  const auto sv = svd.singularValues();
  if (!(sv(1) > 1e-6 * sv(0)) || !(sv(0) > 0.0)) return f;
  f.t = ma - f.R * mb;
  f.ok = true;
  return f;
}

}  // namespace

Expected<ExtrinsicsResult, CalibrateError> calibrate_extrinsics(
    const std::vector<ExtrinsicSample>& samples, const RigidPose& tag_W_T, bool use_orientation) {
  if (samples.size() < 10) return unexpected(CalibrateError::kTooFewSamples);
  std::vector<Eigen::Vector3d> a;
  std::vector<Eigen::Vector3d> b;
  std::vector<Eigen::Matrix3d> Ra;
  std::vector<Eigen::Matrix3d> Rb;
  for (const ExtrinsicSample& s : samples) {
    if (!s.vehicle_W_F.R.allFinite() || !s.vehicle_W_F.p.allFinite() || !s.t_C_T.allFinite() ||
        !s.R_C_T.allFinite()) {
      return unexpected(CalibrateError::kBadLog);
    }
    a.push_back(s.vehicle_W_F.R.transpose() * (tag_W_T.p - s.vehicle_W_F.p));
    b.push_back(s.t_C_T);
    Ra.push_back(s.vehicle_W_F.R.transpose() * tag_W_T.R);  // R_F_T
    Rb.push_back(s.R_C_T);
  }
  // Direction weight: a tag axis counts like a point at the RMS spread of the points, so neither
  // kind of information swamps the other.
  Eigen::Vector3d mb = Eigen::Vector3d::Zero();
  for (const auto& v : b) mb += v;
  mb /= static_cast<double>(b.size());
  double spread2 = 0.0;
  for (const auto& v : b) spread2 += (v - mb).squaredNorm();
  spread2 /= static_cast<double>(b.size());
  const double w_dir = use_orientation ? std::max(spread2, 1e-4) : 0.0;

  std::vector<bool> use(a.size(), true);
  Fit f;
  std::vector<double> res(a.size());
  for (int pass = 0; pass < 2; ++pass) {
    f = solve(a, b, Ra, Rb, use, w_dir);
    if (!f.ok) return unexpected(CalibrateError::kDegenerate);
    for (std::size_t i = 0; i < a.size(); ++i) res[i] = (a[i] - (f.R * b[i] + f.t)).norm();
    std::vector<double> sorted;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (use[i]) sorted.push_back(res[i]);
    }
    std::nth_element(sorted.begin(),
                     sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    const double med = sorted[sorted.size() / 2];
    if (pass == 0) {
      for (std::size_t i = 0; i < a.size(); ++i) use[i] = res[i] <= 3.0 * med + 1e-9;
    }
  }
  ExtrinsicsResult out;
  out.R_F_C = f.R;
  out.t_F_C = f.t;
  double s2 = 0.0;
  double r2 = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!use[i]) continue;
    ++out.samples_used;
    s2 += res[i] * res[i];
    const Eigen::AngleAxisd err(Ra[i].transpose() * f.R * Rb[i]);
    r2 += err.angle() * err.angle();
  }
  if (out.samples_used < 10) return unexpected(CalibrateError::kTooFewSamples);
  out.rms_m = std::sqrt(s2 / out.samples_used);
  out.rms_rot_rad = std::sqrt(r2 / out.samples_used);
  return out;
}

std::string format_log_line(const TagDetection& d, const RigidPose& vehicle_W_F) {
  const Eigen::Quaterniond q(vehicle_W_F.R);
  const Eigen::AngleAxisd aa(d.pose.chosen.R_C_T);
  const Eigen::Vector3d rv = aa.angle() * aa.axis();
  const Eigen::Vector3d& t = d.pose.chosen.t_C_T;
  char buf[512];
  std::snprintf(
      buf, sizeof buf, "%lld,%d,%.6f,%.6f,%.6f,%.9f,%.9f,%.9f,%.9f,%.6f,%.6f,%.6f,%.9f,%.9f,%.9f",
      static_cast<long long>(d.t_capture_us), d.id, vehicle_W_F.p.x(), vehicle_W_F.p.y(),
      vehicle_W_F.p.z(), q.w(), q.x(), q.y(), q.z(), t.x(), t.y(), t.z(), rv.x(), rv.y(), rv.z());
  return buf;
}

Expected<std::vector<ExtrinsicSample>, CalibrateError> parse_log(const std::string& text) {
  std::vector<ExtrinsicSample> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::vector<double> v;
    std::stringstream ls(line);
    std::string field;
    while (std::getline(ls, field, ',')) {
      char* end = nullptr;
      const double x = std::strtod(field.c_str(), &end);
      if (end == field.c_str() || !std::isfinite(x)) return unexpected(CalibrateError::kBadLog);
      v.push_back(x);
    }
    if (v.size() != 15) return unexpected(CalibrateError::kBadLog);
    ExtrinsicSample s;
    s.t_us = static_cast<micros_t>(v[0]);
    s.tag_id = static_cast<int>(v[1]);
    s.vehicle_W_F.p = Eigen::Vector3d(v[2], v[3], v[4]);
    Eigen::Quaterniond q(v[5], v[6], v[7], v[8]);
    if (!(q.norm() > 0.5)) return unexpected(CalibrateError::kBadLog);
    s.vehicle_W_F.R = q.normalized().toRotationMatrix();
    s.t_C_T = Eigen::Vector3d(v[9], v[10], v[11]);
    const Eigen::Vector3d rv(v[12], v[13], v[14]);
    s.R_C_T = rv.norm() > 0.0 ? Eigen::AngleAxisd(rv.norm(), rv.normalized()).toRotationMatrix()
                              : Eigen::Matrix3d::Identity();
    out.push_back(s);
  }
  return out;
}

}  // namespace airdock::perception
