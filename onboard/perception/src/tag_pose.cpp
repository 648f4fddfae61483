// SPDX-License-Identifier: MIT
#include "airdock/perception/tag_pose.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

namespace airdock::perception {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

double reprojection_rms_px(const std::array<Eigen::Vector3d, 4>& obj,
                           const std::array<Eigen::Vector2d, 4>& xn, const Eigen::Matrix3d& R,
                           const Eigen::Vector3d& t, double focal_px) {
  double sum = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector3d p = R * obj[i] + t;
    const Eigen::Vector2d e = Eigen::Vector2d(p.x() / p.z(), p.y() / p.z()) - xn[i];
    sum += e.squaredNorm();
  }
  return focal_px * std::sqrt(sum / 4.0);
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

std::array<Eigen::Vector3d, 4> tag_object_points(double tag_size_m) {
  const double h = 0.5 * tag_size_m;
  return {Eigen::Vector3d(-h, h, 0.0), Eigen::Vector3d(h, h, 0.0), Eigen::Vector3d(h, -h, 0.0),
          Eigen::Vector3d(-h, -h, 0.0)};
}

Expected<TagPose, TagPoseError> estimate_tag_pose(const std::array<Eigen::Vector2d, 4>& xn,
                                                  const TagPoseParams& params,
                                                  const PosePrior& prior) {
  if (!(params.tag_size_m > 0.0) || !(params.focal_px > 0.0) || !(params.corner_sigma_px > 0.0)) {
    return unexpected(TagPoseError::kBadInput);
  }
  for (const auto& x : xn) {
    if (!x.allFinite()) return unexpected(TagPoseError::kBadInput);
  }
  // A quad with (near) zero area has no pose.
  const Eigen::Vector2d d02 = xn[2] - xn[0];
  const Eigen::Vector2d d13 = xn[3] - xn[1];
  const double area = 0.5 * std::abs(d02.x() * d13.y() - d02.y() * d13.x());
  if (area * params.focal_px * params.focal_px < 4.0) return unexpected(TagPoseError::kDegenerate);

  const auto obj = tag_object_points(params.tag_size_m);
  std::vector<cv::Point3d> obj_cv;
  std::vector<cv::Point2d> img_cv;
  for (std::size_t i = 0; i < 4; ++i) {
    obj_cv.emplace_back(obj[i].x(), obj[i].y(), obj[i].z());
    img_cv.emplace_back(xn[i].x(), xn[i].y());
  }
  std::vector<cv::Mat> rvecs;
  std::vector<cv::Mat> tvecs;
  int n = 0;
  try {
    // Normalised coordinates: identity camera matrix, no distortion (already undistorted).
    n = cv::solvePnPGeneric(obj_cv, img_cv, cv::Matx33d::eye(), cv::noArray(), rvecs, tvecs, false,
                            cv::SOLVEPNP_IPPE_SQUARE);
  } catch (const cv::Exception&) {
    return unexpected(TagPoseError::kSolverFailed);
  }
  if (n < 1) return unexpected(TagPoseError::kSolverFailed);

  std::vector<PoseCandidate> cands;
  for (int k = 0; k < n; ++k) {
    cv::Mat Rm;
    cv::Rodrigues(rvecs[static_cast<std::size_t>(k)], Rm);
    PoseCandidate c;
    for (int i = 0; i < 3; ++i) {
      c.t_C_T(i) = tvecs[static_cast<std::size_t>(k)].at<double>(i);
      for (int j = 0; j < 3; ++j) c.R_C_T(i, j) = Rm.at<double>(i, j);
    }
    if (!(c.t_C_T.z() > 0.0) || !c.R_C_T.allFinite()) continue;
    c.reproj_rms_px = reprojection_rms_px(obj, xn, c.R_C_T, c.t_C_T, params.focal_px);
    cands.push_back(c);
  }
  if (cands.empty()) return unexpected(TagPoseError::kBehindCamera);
  std::sort(cands.begin(), cands.end(), [](const PoseCandidate& a, const PoseCandidate& b) {
    return a.reproj_rms_px < b.reproj_rms_px;
  });

  TagPose out;
  out.chosen = cands[0];
  out.other = cands[0];
  out.choice = PoseChoice::kOnlySolution;
  if (cands.size() >= 2) {
    out.has_other = true;
    const PoseCandidate& a = cands[0];
    const PoseCandidate& b = cands[1];
    // The ratio is only meaningful against the noise floor: two fits both within the corner
    // noise are equally plausible however their ratio looks.
    const double ratio = b.reproj_rms_px / std::max(a.reproj_rms_px, params.corner_sigma_px);
    std::size_t pick = 0;
    if (ratio >= params.ratio_threshold) {
      out.choice = PoseChoice::kReprojection;
    } else if (prior.has_normal) {
      const double ea = angle_between(a.R_C_T.col(2), prior.normal_C);
      const double eb = angle_between(b.R_C_T.col(2), prior.normal_C);
      pick = eb < ea ? 1 : 0;
      out.choice = PoseChoice::kPriorNormal;
    } else if (prior.has_down) {
      const double ea = angle_between(a.R_C_T * prior.down_T, prior.gravity_C);
      const double eb = angle_between(b.R_C_T * prior.down_T, prior.gravity_C);
      pick = eb < ea ? 1 : 0;
      out.choice = PoseChoice::kPriorGravity;
    } else {
      out.choice = PoseChoice::kBestReprojection;
    }
    out.chosen = cands[pick];
    out.other = cands[1 - pick];
  }

  // First-order covariance: residual r = f * (pi(R X + t) - x), perturbation R <- exp(dth) R.
  Eigen::Matrix<double, 8, 6> J;
  const Eigen::Matrix3d& R = out.chosen.R_C_T;
  const Eigen::Vector3d& t = out.chosen.t_C_T;
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector3d rx = R * obj[i];
    const Eigen::Vector3d p = rx + t;
    Eigen::Matrix<double, 2, 3> dpi;
    dpi << 1.0 / p.z(), 0.0, -p.x() / (p.z() * p.z()), 0.0, 1.0 / p.z(), -p.y() / (p.z() * p.z());
    dpi *= params.focal_px;
    const auto r = static_cast<Eigen::Index>(2 * i);
    J.block<2, 3>(r, 0) = dpi * (-skew(rx));
    J.block<2, 3>(r, 3) = dpi;
  }
  const Eigen::Matrix<double, 6, 6> info = J.transpose() * J;
  Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(info);
  if (!lu.isInvertible()) return unexpected(TagPoseError::kDegenerate);
  const double s2 = params.corner_sigma_px * params.corner_sigma_px;
  out.cov = s2 * lu.inverse();
  out.cov_t_C = out.cov.block<3, 3>(3, 3) +
                params.cov_floor_m * params.cov_floor_m * Eigen::Matrix3d::Identity();
  out.range_m = t.norm();
  out.obliquity_rad = angle_between(R.col(2), t);
  return out;
}

}  // namespace airdock::perception
