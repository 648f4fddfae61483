// SPDX-License-Identifier: MIT
// dock_calibrate: camera calibration for airdock.
//   dock_calibrate intrinsics --images DIR [--cols 9 --rows 6 --square 0.04] --out CALIB.yml
//       chessboard images -> intrinsics + distortion (keeps the extrinsics of --base if given)
//   dock_calibrate extrinsics --calib CALIB.yml --log DETECTIONS.csv --tag-position n,e,d
//       --tag-rotation rx,ry,rz --out CALIB.yml
//       detections of a tag at a known world pose (R_W_T as a rotation vector, rad) while the
//       vehicle moves -> R_F_C, t_F_C (log format: airdock/perception/calibrate.hpp)
//   dock_calibrate --help | --version
// intrinsics without --base writes identity extrinsics and says so (dock_onboard refuses them
// unless camera.allow_identity_extrinsics).
// Exit codes: 0 ok, 2 usage error (as every airdock program), 3 file error, 4 calibration
// failed.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>

#include "airdock/perception/calibrate.hpp"
#include "airdock/perception/calibration.hpp"
#include "airdock/program_cli11.hpp"

namespace ap = airdock::perception;

namespace {

bool parse3(const std::string& s, Eigen::Vector3d& v) {
  std::stringstream ss(s);
  std::string f;
  int i = 0;
  while (std::getline(ss, f, ',')) {
    if (i >= 3) return false;
    char* end = nullptr;
    v(i) = std::strtod(f.c_str(), &end);
    if (end == f.c_str() || !std::isfinite(v(i))) return false;
    ++i;
  }
  return i == 3;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "airdock camera calibration: intrinsics from chessboards, extrinsics from a tag log"};
  app.require_subcommand(1);
  airdock::program::add_version(app, "dock_calibrate");

  auto* intr = app.add_subcommand("intrinsics", "calibrate intrinsics from chessboard images");
  std::string images;
  std::string out;
  std::string base;
  ap::ChessboardSetup board;
  intr->add_option("--images", images, "folder of chessboard images")->required();
  intr->add_option("--cols", board.inner_cols, "inner corners per row");
  intr->add_option("--rows", board.inner_rows, "inner corners per column");
  intr->add_option("--square", board.square_m, "square edge, m");
  intr->add_option("--base", base, "existing calibration whose extrinsics are kept");
  intr->add_option("--out", out, "output calibration file")->required();

  auto* extr = app.add_subcommand("extrinsics", "calibrate R_F_C, t_F_C from a detection log");
  std::string calib_path;
  std::string log_path;
  std::string tag_pos;
  std::string tag_rot = "0,0,0";
  bool no_orientation = false;
  extr->add_option("--calib", calib_path, "calibration file with the intrinsics")->required();
  extr->add_option("--log", log_path, "detection log (CSV)")->required();
  extr->add_option("--tag-position", tag_pos, "tag centre in the world, n,e,d (m)")->required();
  extr->add_option("--tag-rotation", tag_rot, "R_W_T as a rotation vector rx,ry,rz (rad)");
  extr->add_flag("--points-only", no_orientation, "ignore the tag orientation");
  extr->add_option("--out", out, "output calibration file")->required();

  AIRDOCK_CLI_PARSE(app, argc, argv);

  if (intr->parsed()) {
    const auto res = ap::calibrate_intrinsics_from_folder(images, board);
    if (!res) {
      std::fprintf(stderr, "dock_calibrate: %s\n", ap::to_string(res.error()));
      return 4;
    }
    ap::CameraCalibration c = res->calibration;
    if (!base.empty()) {
      const auto b = ap::load_calibration(base);
      if (!b) {
        std::fprintf(stderr, "dock_calibrate: %s: %s\n", base.c_str(), ap::to_string(b.error()));
        return 3;
      }
      c.R_F_C = b->R_F_C;
      c.t_F_C = b->t_F_C;
    }
    if (!ap::save_calibration(out, c)) {
      std::fprintf(stderr, "dock_calibrate: cannot write %s\n", out.c_str());
      return 3;
    }
    std::printf("intrinsics: %d of %d images used, rms %.4f px, fx %.3f fy %.3f cx %.3f cy %.3f\n",
                res->images_used, res->images_total, res->rms_px, c.fx_px, c.fy_px, c.cx_px,
                c.cy_px);
    if (c.R_F_C == Eigen::Matrix3d::Identity() && c.t_F_C.isZero(0.0))
      std::fprintf(stderr,
                   "dock_calibrate: warning: %s has identity camera-to-body extrinsics (R_F_C = I, "
                   "t_F_C = 0: not measured); dock_onboard refuses them unless "
                   "camera.allow_identity_extrinsics is set. Measure them with dock_calibrate "
                   "extrinsics, or keep measured ones with --base.\n",
                   out.c_str());
    return 0;
  }

  const auto calib = ap::load_calibration(calib_path);
  if (!calib) {
    std::fprintf(stderr, "dock_calibrate: %s: %s\n", calib_path.c_str(),
                 ap::to_string(calib.error()));
    return 3;
  }
  std::ifstream in(log_path);
  if (!in.good()) {
    std::fprintf(stderr, "dock_calibrate: cannot read %s\n", log_path.c_str());
    return 3;
  }
  std::stringstream text;
  text << in.rdbuf();
  const auto samples = ap::parse_log(text.str());
  if (!samples) {
    std::fprintf(stderr, "dock_calibrate: %s\n", ap::to_string(samples.error()));
    return 4;
  }
  ap::RigidPose tag;
  Eigen::Vector3d rv;
  if (!parse3(tag_pos, tag.p) || !parse3(tag_rot, rv)) {
    std::fprintf(stderr, "dock_calibrate: --tag-position/--tag-rotation need three numbers\n");
    return 2;
  }
  tag.R = rv.norm() > 0.0 ? Eigen::AngleAxisd(rv.norm(), rv.normalized()).toRotationMatrix()
                          : Eigen::Matrix3d::Identity();
  const auto ex = ap::calibrate_extrinsics(*samples, tag, !no_orientation);
  if (!ex) {
    std::fprintf(stderr, "dock_calibrate: %s\n", ap::to_string(ex.error()));
    return 4;
  }
  ap::CameraCalibration c = *calib;
  c.R_F_C = ex->R_F_C;
  c.t_F_C = ex->t_F_C;
  if (!ap::save_calibration(out, c)) {
    std::fprintf(stderr, "dock_calibrate: cannot write %s\n", out.c_str());
    return 3;
  }
  std::printf("extrinsics: %d samples, rms %.4f m, %.4f deg; t_F_C = %.4f %.4f %.4f\n",
              ex->samples_used, ex->rms_m, ex->rms_rot_rad * 180.0 / M_PI, c.t_F_C.x(), c.t_F_C.y(),
              c.t_F_C.z());
  return 0;
}
