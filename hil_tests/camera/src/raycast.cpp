// SPDX-License-Identifier: MIT
#include "raycast.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace airdock::camera::detail {
namespace {

struct Hit {
  int label = -1;  // -1: background
  float value = 0.0F;
};

constexpr double kInf = std::numeric_limits<double>::infinity();

// Nearest intersection along ray r (origin at the camera centre).
Hit trace(const Scene& s, const Eigen::Vector3d& r, const Eigen::Vector2d& px) {
  Hit best;
  double best_t = kInf;
  std::size_t k = 0;
  for (const Pattern& p : s.patterns) {
    const cv::Rect2d& b = s.bounds[k++];
    if (b.width > 0.0 && !b.contains(cv::Point2d(px.x(), px.y()))) continue;
    const double den = p.n.dot(r);
    if (std::abs(den) < 1e-12) continue;
    const double t = p.n.dot(p.o) / den;
    if (!(t > 0.0) || t >= best_t) continue;
    const Eigen::Vector3d q = t * r - p.o;
    const double a = (p.ex.dot(q) - p.a0) / p.cell;
    const double bb = (p.ey.dot(q) - p.b0) / p.cell;
    if (a < 0.0 || bb < 0.0 || a >= p.nx || bb >= p.ny) continue;
    best_t = t;
    // The camera sees the printed side when it is on the -n side of the plane: n.o > 0.
    if (p.n.dot(p.o) > 0.0) {
      const int i = static_cast<int>(a);
      const int j = static_cast<int>(bb);
      const bool white = p.cells[j * p.nx + i] != 0;
      best.label = p.label_base + j * p.nx + i;
      best.value = static_cast<float>(white ? p.white : p.black);
    } else {
      best.label = p.label_base + p.nx * p.ny;
      best.value = static_cast<float>(p.back);
    }
  }
  for (const Box& bx : s.boxes) {
    const cv::Rect2d& b = s.bounds[k++];
    if (b.width > 0.0 && !b.contains(cv::Point2d(px.x(), px.y()))) continue;
    // Slab test in box coordinates (Kay & Kajiya 1986).
    const Eigen::Vector3d o = bx.B.transpose() * (-bx.c);
    const Eigen::Vector3d d = bx.B.transpose() * r;
    double t0 = 0.0;
    double t1 = best_t;
    int face = 0;
    bool miss = false;
    for (int ax = 0; ax < 3; ++ax) {
      if (std::abs(d(ax)) < 1e-15) {
        if (std::abs(o(ax)) > bx.half(ax)) {
          miss = true;
          break;
        }
        continue;
      }
      double ta = (-bx.half(ax) - o(ax)) / d(ax);
      double tb = (bx.half(ax) - o(ax)) / d(ax);
      int f = 2 * ax;
      if (ta > tb) {
        std::swap(ta, tb);
        f = 2 * ax + 1;
      }
      if (ta > t0) {
        t0 = ta;
        face = f;
      }
      t1 = std::min(t1, tb);
      if (t0 > t1) {
        miss = true;
        break;
      }
    }
    if (miss || !(t0 > 0.0) || t0 >= best_t) continue;
    best_t = t0;
    best.label = bx.label_base + face;
    // Faces shaded differently so the box reads as a solid.
    static constexpr double kFaceShade[6] = {1.0, 0.85, 1.15, 0.7, 0.92, 1.05};
    best.value = static_cast<float>(bx.shade * kFaceShade[face]);
  }
  return best;
}

}  // namespace

Rays::Rays(const perception::CameraCalibration& c) : c_(c) {
  bool has_dist = false;
  for (double k : c.dist) has_dist = has_dist || k != 0.0;
  if (!has_dist) return;
  // The undistortion is smooth: an exact solve every kStep pixel corners and bilinear
  // interpolation in between is within ~1e-3 px for machine-vision lenses, 16x cheaper to build.
  const int gw = c.width_px / kStep + 2;
  const int gh = c.height_px / kStep + 2;
  map_.create(gh, gw, CV_64FC2);
  for (int j = 0; j < gh; ++j) {
    auto* row = map_.ptr<cv::Vec2d>(j);
    for (int i = 0; i < gw; ++i) {
      const Eigen::Vector2d xn =
          perception::undistort_to_normalized(c, {i * kStep - 0.5, j * kStep - 0.5});
      row[i] = cv::Vec2d(xn.x(), xn.y());
    }
  }
}

Eigen::Vector2d Rays::corner(int i, int j) const {
  if (map_.empty()) {
    return {(i - 0.5 - c_.cx_px) / c_.fx_px, (j - 0.5 - c_.cy_px) / c_.fy_px};
  }
  const int gi = std::min(i / kStep, map_.cols - 2);
  const int gj = std::min(j / kStep, map_.rows - 2);
  const double fx = static_cast<double>(i - gi * kStep) / kStep;
  const double fy = static_cast<double>(j - gj * kStep) / kStep;
  const cv::Vec2d a = map_.at<cv::Vec2d>(gj, gi);
  const cv::Vec2d b = map_.at<cv::Vec2d>(gj, gi + 1);
  const cv::Vec2d d = map_.at<cv::Vec2d>(gj + 1, gi);
  const cv::Vec2d e = map_.at<cv::Vec2d>(gj + 1, gi + 1);
  const cv::Vec2d v = (1 - fy) * ((1 - fx) * a + fx * b) + fy * ((1 - fx) * d + fx * e);
  return {v[0], v[1]};
}

cv::Rect finish_scene(Scene& scene, const perception::CameraCalibration& c) {
  const cv::Rect image(0, 0, c.width_px, c.height_px);
  scene.bounds.clear();
  bool behind = false;
  double x0 = kInf, y0 = kInf, x1 = -kInf, y1 = -kInf;
  auto add_bounds = [&](const std::vector<Eigen::Vector3d>& pts, double feature_m) {
    double bx0 = kInf, by0 = kInf, bx1 = -kInf, by1 = -kInf;
    bool any_behind = false;
    double zmax = 0.0;
    for (const Eigen::Vector3d& p : pts) {
      if (p.z() < 0.02) {
        any_behind = true;
        continue;
      }
      zmax = std::max(zmax, p.z());
      // Also the ray's direction: distortion bends straight edges, so pad by 2 % + 3 px below.
      const Eigen::Vector2d px = perception::project(c, p);
      bx0 = std::min(bx0, px.x());
      by0 = std::min(by0, px.y());
      bx1 = std::max(bx1, px.x());
      by1 = std::max(by1, px.y());
    }
    if (any_behind) {
      behind = true;
      scene.bounds.emplace_back();  // test everywhere
      return;
    }
    const double pad = 3.0 + 0.02 * std::max(bx1 - bx0, by1 - by0);
    scene.bounds.emplace_back(bx0 - pad, by0 - pad, bx1 - bx0 + 2 * pad, by1 - by0 + 2 * pad);
    x0 = std::min(x0, bx0 - pad);
    y0 = std::min(y0, by0 - pad);
    x1 = std::max(x1, bx1 + pad);
    y1 = std::max(y1, by1 + pad);
    scene.min_feature_px = std::min(scene.min_feature_px, feature_m * c.fx_px / zmax);
  };
  for (const Pattern& p : scene.patterns) {
    const double a1 = p.a0 + p.nx * p.cell;
    const double b1 = p.b0 + p.ny * p.cell;
    add_bounds({p.o + p.a0 * p.ex + p.b0 * p.ey, p.o + a1 * p.ex + p.b0 * p.ey,
                p.o + a1 * p.ex + b1 * p.ey, p.o + p.a0 * p.ex + b1 * p.ey},
               p.cell);
  }
  for (const Box& b : scene.boxes) {
    std::vector<Eigen::Vector3d> v;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d s((k & 1) ? 1.0 : -1.0, (k & 2) ? 1.0 : -1.0, (k & 4) ? 1.0 : -1.0);
      v.push_back(b.c + b.B * s.cwiseProduct(b.half));
    }
    add_bounds(v, 2.0 * b.half.minCoeff());
  }
  if (behind) return image;
  if (!(x1 > x0) || !(y1 > y0)) return {};
  cv::Rect r(static_cast<int>(std::floor(x0)), static_cast<int>(std::floor(y0)),
             static_cast<int>(std::ceil(x1 - std::floor(x0))) + 1,
             static_cast<int>(std::ceil(y1 - std::floor(y0))) + 1);
  return r & image;
}

void cast(const Scene& scene, const Rays& rays, const cv::Rect& roi, int supersample, cv::Mat& img,
          cv::Point origin) {
  if (roi.width <= 0 || roi.height <= 0) return;
  const int gw = roi.width + 1;
  const int gh = roi.height + 1;
  std::vector<Hit> grid(static_cast<std::size_t>(gw) * static_cast<std::size_t>(gh));
  std::vector<Eigen::Vector2d> ray(grid.size());
  for (int j = 0; j < gh; ++j) {
    for (int i = 0; i < gw; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * gw + i;
      ray[k] = rays.corner(roi.x + i, roi.y + j);
      grid[k] = trace(scene, {ray[k].x(), ray[k].y(), 1.0}, {roi.x + i - 0.5, roi.y + j - 0.5});
    }
  }
  const int s = std::max(1, supersample);
  const int n = s * s;
  int stride = s + 1;  // coprime with n, so (q * stride) % n is a permutation
  while (std::gcd(stride, n) != 1) ++stride;
  const bool force = scene.min_feature_px < 2.0;  // sub-2-px features can hide between corners
  for (int j = 0; j < roi.height; ++j) {
    float* row = img.ptr<float>(roi.y + j - origin.y) - origin.x;  // indexed by image column
    for (int i = 0; i < roi.width; ++i) {
      const std::size_t k00 = static_cast<std::size_t>(j) * gw + i;
      const std::size_t k10 = k00 + 1;
      const std::size_t k01 = k00 + gw;
      const std::size_t k11 = k01 + 1;
      const int l = grid[k00].label;
      const bool uniform = grid[k10].label == l && grid[k01].label == l && grid[k11].label == l;
      const int u = roi.x + i;
      if (uniform && !force) {
        if (l >= 0) row[u] = grid[k00].value;
        continue;
      }
      const float bg = row[u];
      double sum = 0.0;
      for (int q = 0; q < n; ++q) {
        // N-rooks pattern: n distinct x and n distinct y offsets, so an axis-aligned edge is
        // resolved to 1/n px (a regular s x s grid resolves it only to 1/s).
        const double fx = (q + 0.5) / n;
        const double fy = ((q * stride) % n + 0.5) / n;
        // Bilinear interpolation of the corner rays (exact without distortion).
        const Eigen::Vector2d xn = (1 - fy) * ((1 - fx) * ray[k00] + fx * ray[k10]) +
                                   fy * ((1 - fx) * ray[k01] + fx * ray[k11]);
        const Hit h = trace(scene, {xn.x(), xn.y(), 1.0}, {u - 0.5 + fx, roi.y + j - 0.5 + fy});
        sum += h.label >= 0 ? static_cast<double>(h.value) : static_cast<double>(bg);
      }
      row[u] = static_cast<float>(sum / n);
    }
  }
}

}  // namespace airdock::camera::detail
