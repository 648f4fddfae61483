// SPDX-License-Identifier: MIT
#include "airdock/perception/tag_detector.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "tag_family_internal.hpp"

namespace airdock::perception {
namespace {

// Bilinear sample of an 8-bit image (OpenCV convention: integer = pixel centre); false outside.
bool sample(const ImageView& im, double x, double y, double& out) {
  if (!(x >= 0.0 && y >= 0.0 && x <= im.width - 1.0 && y <= im.height - 1.0)) return false;
  const int x0 = std::min(static_cast<int>(x), im.width - 2);
  const int y0 = std::min(static_cast<int>(y), im.height - 2);
  const double fx = x - x0;
  const double fy = y - y0;
  const std::uint8_t* r0 = im.data + static_cast<std::ptrdiff_t>(y0) * im.stride_bytes + x0;
  const std::uint8_t* r1 = r0 + im.stride_bytes;
  out = (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
  return true;
}

// Distortion-aware sub-pixel corner refinement. apriltag fits straight lines in the DISTORTED
// image, which bends a large tag's edges (0.75 px corner RMS at 0.5 m with k1 = -0.05 in our
// golden test), and its fit on axis-aligned edges is biased by ~0.1-0.2 px. Here each side of
// the black border is sampled at points on the straight line between the corners in UNDISTORTED
// coordinates; at each point the edge is located along the local normal in the image by the area
// (first-moment) method: for a profile normalised to w = 0 (black) .. 1 (white) over [-a, a],
// the step lies at s0 = a - integral(w) -- unbiased for any symmetric blur. The edge points are
// undistorted, a line is fitted to each side (total least squares), and adjacent lines are
// intersected. Returns false (keep apriltag's corners) when a side has too few good points.
bool refine_corners(const ImageView& im, const CameraCalibration& cal, int cells_across,
                    std::array<Eigen::Vector2d, 4>& corners_px) {
  std::array<Eigen::Vector2d, 4> xn;
  for (std::size_t i = 0; i < 4; ++i) xn[i] = undistort_to_normalized(cal, corners_px[i]);
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& c : corners_px) centre += 0.25 * c;
  std::array<Eigen::Vector3d, 4> lines;  // a x + b y + c = 0 in normalised coordinates
  for (std::size_t side = 0; side < 4; ++side) {
    const Eigen::Vector2d& A = xn[side];
    const Eigen::Vector2d& B = xn[(side + 1) % 4];
    const double len_px = (corners_px[(side + 1) % 4] - corners_px[side]).norm();
    // The profile runs across the side, so the cell width that bounds it is that of the
    // neighbouring sides (foreshortened on a tilted tag): use the shortest side.
    double min_side = len_px;
    for (std::size_t q = 0; q < 4; ++q) {
      min_side = std::min(min_side, (corners_px[(q + 1) % 4] - corners_px[q]).norm());
    }
    const double cell_px = min_side / cells_across;
    // Below ~3 px a cell the profile window (half a cell each side) is truncated by the blur and
    // the neighbouring data cells; apriltag's own corners are kept there.
    if (cell_px < 3.0) return false;
    const double a = std::min(0.5 * cell_px, 4.0);
    // An exact number of steps across [-a, a]: a window of 2a + h instead of 2a would shift every
    // edge by up to h (a 0.12 px bias measured before this was fixed).
    const int steps = std::max(8, static_cast<int>(std::lround(2.0 * a / 0.25)));
    const double h = 2.0 * a / steps;
    const int m = std::clamp(static_cast<int>(len_px / 2.0), 6, 48);
    std::vector<Eigen::Vector2d> pts;
    for (int k = 0; k < m; ++k) {
      const double f = 0.12 + 0.76 * (k + 0.5) / m;  // stay clear of the corners
      const Eigen::Vector2d pn = A + f * (B - A);
      const Eigen::Vector2d p = distort_normalized(cal, pn);
      const Eigen::Vector2d tan = distort_normalized(cal, pn + 1e-4 * (B - A)) -
                                  distort_normalized(cal, pn - 1e-4 * (B - A));
      Eigen::Vector2d nrm(-tan.y(), tan.x());
      nrm.normalize();
      if (nrm.dot(p - centre) < 0.0) nrm = -nrm;  // outward, towards the white ring
      double w_val = 0.0;
      double b_val = 0.0;
      if (!sample(im, p.x() + 0.5 * cell_px * nrm.x(), p.y() + 0.5 * cell_px * nrm.y(), w_val) ||
          !sample(im, p.x() - 0.5 * cell_px * nrm.x(), p.y() - 0.5 * cell_px * nrm.y(), b_val)) {
        continue;
      }
      if (w_val - b_val < 20.0) continue;
      double integral = 0.0;
      bool ok = true;
      for (int q = 0; q < steps; ++q) {
        const double s = -a + (q + 0.5) * h;
        double v = 0.0;
        if (!sample(im, p.x() + s * nrm.x(), p.y() + s * nrm.y(), v)) {
          ok = false;
          break;
        }
        integral += std::clamp((v - b_val) / (w_val - b_val), 0.0, 1.0) * h;
      }
      if (!ok) continue;
      const double s0 = a - integral;
      pts.push_back(undistort_to_normalized(cal, p + s0 * nrm));
    }
    if (pts.size() < 5) return false;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& q : pts) mean += q;
    mean /= static_cast<double>(pts.size());
    Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
    for (const auto& q : pts) S += (q - mean) * (q - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(S);
    const Eigen::Vector2d n = es.eigenvectors().col(0);  // smallest eigenvalue: the normal
    lines[side] = Eigen::Vector3d(n.x(), n.y(), -n.dot(mean));
  }
  std::array<Eigen::Vector2d, 4> refined;
  for (std::size_t i = 0; i < 4; ++i) {
    // Corner i lies between side i-1 (from corner i-1 to i) and side i (from i to i+1).
    const Eigen::Vector3d x = lines[(i + 3) % 4].cross(lines[i]);
    if (std::abs(x.z()) < 1e-12) return false;
    const Eigen::Vector2d c(x.x() / x.z(), x.y() / x.z());
    refined[i] = distort_normalized(cal, c);
    // A refinement that moves a corner by more than a cell is a failure, not an improvement.
    if (!refined[i].allFinite() ||
        (refined[i] - corners_px[i]).norm() >
            std::max(1.5, (corners_px[(i + 1) % 4] - corners_px[i]).norm() / cells_across)) {
      return false;
    }
  }
  corners_px = refined;
  return true;
}

}  // namespace

struct TagDetector::Impl {
  DetectorConfig cfg;
  CameraCalibration calib;
  detail::FamilyFns fns;
  apriltag_family_t* fam = nullptr;
  apriltag_detector_t* td = nullptr;

  // Track of the primary tag (the lowest accepted id seen last frame).
  bool have_track = false;
  int track_id = -1;
  micros_t track_t_us = 0;
  Eigen::Vector3d track_p_W = Eigen::Vector3d::Zero();
  double track_side_px = 0.0;
  double track_range_m = 1.0;
  // Last world normal per id, the ambiguity prior.
  struct NormalPrior {
    micros_t t_us = 0;
    Eigen::Vector3d normal_W = Eigen::Vector3d::UnitX();
  };
  std::map<int, NormalPrior> normals;

  ~Impl() {
    if (td != nullptr) apriltag_detector_destroy(td);
    if (fam != nullptr) fns.destroy(fam);
  }

  // The flight code's prediction of the tag (set_prediction).
  bool have_prediction = false;
  micros_t prediction_t_us = 0;
  Eigen::Vector3d prediction_p_W = Eigen::Vector3d::Zero();
  double prediction_sigma_m = 0.0;
  cv::Mat upsampled;  // the enlarged ROI (reused: no allocation per frame once sized)

  struct Roi {
    int x = 0, y = 0, w = 0, h = 0;
    double decimate = 1.0;
    int upsample = 1;  // the ROI is enlarged this many times before apriltag (then decimate 1)
  };
  // The ROI around a pixel for a tag expected side_px wide with half-size half_px (clipped to the
  // image; false when too small), decimated or upsampled by the range policy.
  bool roi_around(const Eigen::Vector2d& c, double side_px, double half_px, int width, int height,
                  Roi& roi) const;

  // Runs apriltag on a sub-rectangle of the image (a view, no copy) and appends accepted
  // detections. Returns the number accepted.
  int search(const ImageView& img, const Roi& roi, micros_t t_us, const RigidPose& cam_W_C,
             FrameResult& out);
  const ImageView* image = nullptr;  // the frame being processed (for corner refinement)
  TagDetection make_detection(const apriltag_detection_t& det, const Roi& roi, micros_t t_us,
                              const RigidPose& cam_W_C, FrameResult& out, bool& ok);
};

const char* to_string(DetectorConfigError e) {
  switch (e) {
    case DetectorConfigError::kUnknownFamily:
      return "unknown tag family";
    case DetectorConfigError::kBadTagSize:
      return "tag size must be > 0";
    case DetectorConfigError::kBadThreads:
      return "threads must be 1..16";
    case DetectorConfigError::kBadDecimate:
      return "full_frame_decimate must be 1..8";
    case DetectorConfigError::kNoAcceptedIds:
      return "no accepted ids (or id out of family)";
    case DetectorConfigError::kBadCalibration:
      return "invalid camera calibration";
    case DetectorConfigError::kBadParameter:
      return "detector parameter out of range";
    case DetectorConfigError::kLibraryFailure:
      return "apriltag library failure";
  }
  return "unknown detector configuration error";
}

const char* to_string(DetectError e) {
  switch (e) {
    case DetectError::kNullImage:
      return "null or empty image";
    case DetectError::kSizeMismatch:
      return "image size differs from the calibration";
    case DetectError::kBadStride:
      return "image stride smaller than its width";
    case DetectError::kBadPose:
      return "vehicle pose not finite or not a rotation";
  }
  return "unknown detect error";
}

Expected<std::unique_ptr<TagDetector>, DetectorConfigError> TagDetector::create(
    const DetectorConfig& config, const CameraCalibration& calibration) {
  if (!validate(calibration)) return unexpected(DetectorConfigError::kBadCalibration);
  const detail::FamilyFns fns = detail::family_fns(config.family);
  if (fns.create == nullptr) return unexpected(DetectorConfigError::kUnknownFamily);
  if (!(config.tag_size_m > 0.0) || !std::isfinite(config.tag_size_m)) {
    return unexpected(DetectorConfigError::kBadTagSize);
  }
  if (config.threads < 1 || config.threads > 16)
    return unexpected(DetectorConfigError::kBadThreads);
  if (!(config.full_frame_decimate >= 1.0 && config.full_frame_decimate <= 8.0)) {
    return unexpected(DetectorConfigError::kBadDecimate);
  }
  if (config.max_hamming < 0 || config.max_hamming > 3 || !(config.min_side_px >= 0.0) ||
      !(config.roi_margin >= 0.0) || config.roi_pad_px < 0 || !(config.roi_target_side_px > 8.0) ||
      !(config.corner_sigma_px > 0.0) || !(config.ambiguity_ratio > 1.0) ||
      !(config.upsample_below_side_px >= 0.0) || !(config.upsample_target_side_px > 8.0) ||
      config.max_upsample < 1 || config.max_upsample > 4 || config.prediction_timeout_us < 0 ||
      !(config.prediction_max_half_px >= 24.0) || !config.bar_offset_T.allFinite() ||
      !(config.down_T.norm() > 0.5) || config.track_timeout_us < 0 || config.prior_timeout_us < 0) {
    return unexpected(DetectorConfigError::kBadParameter);
  }
  auto impl = std::make_unique<Impl>();
  impl->cfg = config;
  impl->cfg.down_T.normalize();
  impl->calib = calibration;
  impl->fns = fns;
  impl->fam = fns.create();
  if (impl->fam == nullptr) return unexpected(DetectorConfigError::kLibraryFailure);
  if (config.accepted_ids.empty()) return unexpected(DetectorConfigError::kNoAcceptedIds);
  for (int id : config.accepted_ids) {
    if (id < 0 || static_cast<std::uint32_t>(id) >= impl->fam->ncodes) {
      return unexpected(DetectorConfigError::kNoAcceptedIds);
    }
  }
  impl->td = apriltag_detector_create();
  if (impl->td == nullptr) return unexpected(DetectorConfigError::kLibraryFailure);
  // The quick-decode table only corrects max_hamming bits: fewer bits, fewer false decodes.
  apriltag_detector_add_family_bits(impl->td, impl->fam, config.max_hamming);
  impl->td->nthreads = config.threads;
  impl->td->quad_sigma = config.quad_sigma;
  impl->td->refine_edges = config.refine_edges;
  impl->td->decode_sharpening = config.decode_sharpening;
  impl->td->debug = false;
  return std::unique_ptr<TagDetector>(new TagDetector(std::move(impl)));
}

TagDetector::TagDetector(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TagDetector::~TagDetector() = default;

void TagDetector::reset() {
  impl_->have_track = false;
  impl_->normals.clear();
}

void TagDetector::set_prediction(micros_t t_us, const Eigen::Vector3d& p_W_tag, double sigma_m) {
  Impl& s = *impl_;
  s.have_prediction = p_W_tag.allFinite() && std::isfinite(sigma_m) && sigma_m > 0.0;
  s.prediction_t_us = t_us;
  s.prediction_p_W = p_W_tag;
  s.prediction_sigma_m = sigma_m;
}

bool TagDetector::Impl::roi_around(const Eigen::Vector2d& c, double side_px, double half_px,
                                   int width, int height, Roi& roi) const {
  const int x0 = std::max(0, static_cast<int>(std::floor(c.x() - half_px)));
  const int y0 = std::max(0, static_cast<int>(std::floor(c.y() - half_px)));
  const int x1 = std::min(width, static_cast<int>(std::ceil(c.x() + half_px)) + 1);
  const int y1 = std::min(height, static_cast<int>(std::ceil(c.y() + half_px)) + 1);
  if (x1 - x0 < 24 || y1 - y0 < 24) return false;
  roi = Roi{x0, y0, x1 - x0, y1 - y0, 1.0, 1};
  if (cfg.upsample_below_side_px > 0.0 && side_px < cfg.upsample_below_side_px) {
    roi.upsample = std::clamp(static_cast<int>(std::ceil(cfg.upsample_target_side_px / side_px)), 2,
                              std::max(2, cfg.max_upsample));
  } else {
    roi.decimate = std::clamp(std::floor(side_px / cfg.roi_target_side_px), 1.0, 4.0);
  }
  return true;
}
bool TagDetector::tracking() const {
  return impl_->have_track;
}
const DetectorConfig& TagDetector::config() const {
  return impl_->cfg;
}
const CameraCalibration& TagDetector::calibration() const {
  return impl_->calib;
}

TagDetection TagDetector::Impl::make_detection(const apriltag_detection_t& det, const Roi& roi,
                                               micros_t t_us, const RigidPose& cam_W_C,
                                               FrameResult& out, bool& ok) {
  ok = false;
  TagDetection d;
  d.id = det.id;
  d.hamming = det.hamming;
  d.decision_margin = static_cast<double>(det.decision_margin);
  d.t_capture_us = t_us;
  // apriltag's corners are +0.5 px from OpenCV's convention (measured-baselines.md section 3,
  // AprilRobotics/apriltag#121); the ROI offset takes them back to full-image pixels.
  // In an ROI enlarged k times (cv::resize maps pixel centres: u_k + 0.5 = k (u + 0.5)), the
  // apriltag coordinate a is the OpenCV coordinate a / k - 0.5 of the ROI.
  const double k = static_cast<double>(roi.upsample);
  for (std::size_t i = 0; i < 4; ++i) {
    d.corners_px[i] = Eigen::Vector2d(det.p[i][0] / k - 0.5 + roi.x, det.p[i][1] / k - 0.5 + roi.y);
  }
  d.centre_px = Eigen::Vector2d(det.c[0] / k - 0.5 + roi.x, det.c[1] / k - 0.5 + roi.y);
  double side = 1e9;
  for (std::size_t i = 0; i < 4; ++i) {
    side = std::min(side, (d.corners_px[(i + 1) % 4] - d.corners_px[i]).norm());
  }
  if (side < cfg.min_side_px) {
    ++out.rejected_small;
    return d;
  }
  if (cfg.refine_corners) {
    // Twice: the second pass samples along the better first-pass edges.
    for (int pass = 0; pass < 2; ++pass) {
      if (!refine_corners(*image, calib, fam->width_at_border, d.corners_px)) break;
    }
  }
  std::array<Eigen::Vector2d, 4> xn;
  for (std::size_t i = 0; i < 4; ++i) xn[i] = undistort_to_normalized(calib, d.corners_px[i]);

  PosePrior prior;
  prior.has_down = true;
  prior.gravity_C = cam_W_C.R.transpose() * Eigen::Vector3d::UnitZ();  // NED: gravity is +z
  prior.down_T = cfg.down_T;
  const auto it = normals.find(det.id);
  if (it != normals.end() && t_us - it->second.t_us <= cfg.prior_timeout_us &&
      t_us >= it->second.t_us) {
    prior.has_normal = true;
    prior.normal_C = cam_W_C.R.transpose() * it->second.normal_W;
  }
  TagPoseParams pp;
  pp.tag_size_m = cfg.tag_size_m;
  pp.focal_px = 0.5 * (calib.fx_px + calib.fy_px);
  pp.corner_sigma_px = cfg.corner_sigma_px;
  pp.ratio_threshold = cfg.ambiguity_ratio;
  const auto pose = estimate_tag_pose(xn, pp, prior);
  if (!pose) {
    ++out.rejected_pose;
    return d;
  }
  d.pose = *pose;
  const Eigen::Matrix3d& R_C_T = d.pose.chosen.R_C_T;
  const Eigen::Vector3d& t_C_T = d.pose.chosen.t_C_T;
  // D^W = p_F + R_W_F (t_F_C + R_F_C D^C) = p_W_C + R_W_C D^C (DESIGN.md section 6).
  d.p_W_tag = cam_W_C.p + cam_W_C.R * t_C_T;
  d.p_W_bar = cam_W_C.p + cam_W_C.R * (t_C_T + R_C_T * cfg.bar_offset_T);
  d.cov_W = cam_W_C.R * d.pose.cov_t_C * cam_W_C.R.transpose();
  d.R_W_T = cam_W_C.R * R_C_T;
  d.normal_W = d.R_W_T.col(2);
  ok = true;
  return d;
}

int TagDetector::Impl::search(const ImageView& img, const Roi& roi, micros_t t_us,
                              const RigidPose& cam_W_C, FrameResult& out) {
  std::uint8_t* roi_data = const_cast<std::uint8_t*>(
      img.data + static_cast<std::ptrdiff_t>(roi.y) * img.stride_bytes + roi.x);
  td->quad_decimate = static_cast<float>(roi.decimate);
  if (roi.upsample > 1) {
    // Far tag: enlarge the ROI (bilinear) so that its cells have the ~3 px apriltag needs.
    const cv::Mat src(roi.h, roi.w, CV_8UC1, roi_data, static_cast<std::size_t>(img.stride_bytes));
    cv::resize(src, upsampled, cv::Size(roi.w * roi.upsample, roi.h * roi.upsample), 0.0, 0.0,
               cv::INTER_CUBIC);
    td->quad_decimate = 1.0F;
  }
  image_u8_t view = roi.upsample > 1
                        ? image_u8_t{upsampled.cols, upsampled.rows,
                                     static_cast<int32_t>(upsampled.step), upsampled.data}
                        : image_u8_t{roi.w, roi.h, img.stride_bytes, roi_data};
  zarray_t* dets = apriltag_detector_detect(td, &view);
  out.upsample = roi.upsample;
  out.roi_x = roi.x;
  out.roi_y = roi.y;
  out.roi_w = roi.w;
  out.roi_h = roi.h;
  int accepted = 0;
  for (int i = 0; i < zarray_size(dets); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(dets, i, &det);
    if (det->hamming > cfg.max_hamming) {
      ++out.rejected_hamming;
      continue;
    }
    if (std::find(cfg.accepted_ids.begin(), cfg.accepted_ids.end(), det->id) ==
        cfg.accepted_ids.end()) {
      ++out.rejected_id;
      continue;
    }
    if (static_cast<double>(det->decision_margin) < cfg.min_decision_margin) {
      ++out.rejected_margin;
      continue;
    }
    bool ok = false;
    TagDetection d = make_detection(*det, roi, t_us, cam_W_C, out, ok);
    if (!ok) continue;
    // One detection per id: keep the stronger if a tag is somehow reported twice.
    auto same = std::find_if(out.detections.begin(), out.detections.end(),
                             [&](const TagDetection& o) { return o.id == d.id; });
    if (same != out.detections.end()) {
      if (same->decision_margin < d.decision_margin) *same = d;
      continue;
    }
    out.detections.push_back(d);
    ++accepted;
  }
  apriltag_detections_destroy(dets);
  return accepted;
}

Expected<FrameResult, DetectError> TagDetector::detect(const ImageView& image,
                                                       micros_t t_capture_us,
                                                       const RigidPose& vehicle_W_F) {
  Impl& s = *impl_;
  if (image.data == nullptr || image.width <= 0 || image.height <= 0) {
    return unexpected(DetectError::kNullImage);
  }
  if (image.width != s.calib.width_px || image.height != s.calib.height_px) {
    return unexpected(DetectError::kSizeMismatch);
  }
  if (image.stride_bytes < image.width) return unexpected(DetectError::kBadStride);
  const double ortho =
      (vehicle_W_F.R.transpose() * vehicle_W_F.R - Eigen::Matrix3d::Identity()).norm();
  if (!vehicle_W_F.R.allFinite() || !vehicle_W_F.p.allFinite() || !(ortho < 1e-3)) {
    return unexpected(DetectError::kBadPose);
  }
  const RigidPose cam = camera_pose_in_world(vehicle_W_F, s.calib);
  s.image = &image;
  FrameResult out;
  const Impl::Roi full{0, 0, image.width, image.height, s.cfg.full_frame_decimate};

  if (s.have_track &&
      (t_capture_us - s.track_t_us > s.cfg.track_timeout_us || t_capture_us < s.track_t_us)) {
    s.have_track = false;
  }
  bool searched_roi = false;
  int found = 0;
  if (s.cfg.tracking && s.have_track) {
    // Predicted position: the last world position seen from the current camera pose. This is
    // what keeps the ROI on the tag while the vehicle rotates fast (1 rad/s moves the image by
    // ~30 px per 33 ms frame at f = 900 px).
    const Eigen::Vector3d p_C = cam.R.transpose() * (s.track_p_W - cam.p);
    const Eigen::Vector2d c = project(s.calib, p_C);
    if (p_C.z() > 0.05 && c.allFinite()) {
      const double side = s.track_side_px * s.track_range_m / p_C.norm();
      const double half = (0.5 + s.cfg.roi_margin) * side + s.cfg.roi_pad_px;
      Impl::Roi roi;
      if (s.roi_around(c, side, half, image.width, image.height, roi)) {
        searched_roi = true;
        out.mode = SearchMode::kRoi;
        found = s.search(image, roi, t_capture_us, cam, out);
      }
    }
  } else if (s.have_prediction && t_capture_us >= s.prediction_t_us - s.cfg.prediction_timeout_us &&
             t_capture_us - s.prediction_t_us <= s.cfg.prediction_timeout_us) {
    // No track: where the flight code expects the tag (its size from the range and the tag's
    // edge; the ROI grown by 3 sigma of the predicted position at that range).
    const Eigen::Vector3d p_C = cam.R.transpose() * (s.prediction_p_W - cam.p);
    const Eigen::Vector2d c = project(s.calib, p_C);
    if (p_C.z() > 0.3 && c.allFinite()) {
      const double f = 0.5 * (s.calib.fx_px + s.calib.fy_px);
      const double side = f * s.cfg.tag_size_m / p_C.norm();
      const double half = std::min(s.cfg.prediction_max_half_px,
                                   (0.5 + s.cfg.roi_margin) * side + s.cfg.roi_pad_px +
                                       3.0 * f * s.prediction_sigma_m / p_C.z());
      Impl::Roi roi;
      if (s.roi_around(c, side, half, image.width, image.height, roi)) {
        searched_roi = true;
        out.mode = SearchMode::kRoi;
        out.predicted = true;
        found = s.search(image, roi, t_capture_us, cam, out);
      }
    }
  }
  if (found == 0 && (!searched_roi || s.cfg.full_frame_fallback)) {
    out.mode = searched_roi ? SearchMode::kRoiThenFullFrame : SearchMode::kFullFrame;
    found = s.search(image, full, t_capture_us, cam, out);
  }
  std::sort(out.detections.begin(), out.detections.end(),
            [](const TagDetection& a, const TagDetection& b) { return a.id < b.id; });
  for (const TagDetection& d : out.detections) {
    s.normals[d.id] = Impl::NormalPrior{t_capture_us, d.normal_W};
  }
  if (!out.detections.empty()) {
    const TagDetection& d = out.detections.front();
    double side = 0.0;
    for (std::size_t i = 0; i < 4; ++i)
      side += (d.corners_px[(i + 1) % 4] - d.corners_px[i]).norm();
    s.have_track = true;
    s.track_id = d.id;
    s.track_t_us = t_capture_us;
    s.track_p_W = d.p_W_tag;
    s.track_side_px = 0.25 * side;
    s.track_range_m = std::max(0.05, d.pose.range_m);
  } else if (out.mode == SearchMode::kRoiThenFullFrame) {
    // Not in the ROI and not in the full frame: the tag is gone, stop paying for the ROI.
    // (Without the fallback the track is kept until track_timeout_us: the ROI is tried again.)
    s.have_track = false;
  }
  return out;
}

}  // namespace airdock::perception
