// SPDX-License-Identifier: MIT
#include "airdock/bench/realism.hpp"

#include <algorithm>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "airdock/bench/setup.hpp"

namespace airdock::bench {

void apply_realistic_sensors(Scenario& s, world::Rng rng) {
  if (s.sensors != SensorProfile::kRealistic) return;
  auto around = [&rng](double nominal, double lo_factor, double hi_factor) {
    return nominal * rng.uniform(lo_factor, hi_factor);
  };
  // GNSS, both receivers (ZED-F9P class RTK on one base).
  for (world::GnssParams* g : {&s.leader_gnss, &s.follower_gnss}) {
    // 1 cm CEP is the datasheet's open-sky figure; near the trolley's frame and the follower's
    // props multipath makes it worse, never better (assumed x0.8-1.6).
    g->sigma_h_m = around(g->sigma_h_m, 0.8, 1.6);
    g->sigma_v_m = around(g->sigma_v_m, 0.8, 1.6);
    g->latency_min_s = around(g->latency_min_s, 0.8, 1.4);
    g->latency_max_s = std::max(g->latency_min_s, around(g->latency_max_s, 0.8, 1.4));
    // RTK float episodes: about one every 2 min per receiver, 2-10 s each (cycle slips under
    // the tilt of a manoeuvring follower / RTCM gaps on the radio; u-blox F9 integration manual:
    // float after a slip until the ambiguities re-fix, seconds); dm-level float error.
    g->float_rate_hz = 1.0 / 120.0;
    // Wrong integer fixes: rare (F9P fix reliability "> 99.9 %" of epochs; here one every
    // 15 min per receiver, 1-5 s, 0.1-0.5 m, still flagged fixed with cm accuracy).
    g->false_fix_rate_hz = 1.0 / 900.0;
    // hAcc/vAcc is the receiver's estimate: within a factor ~1.5 of the true sigma (assumed).
    g->accuracy_log_sigma = 0.4;
  }
  // The follower's receiver (UART to the companion) also drops out: USB/UART resets and the
  // receiver's own re-acquisition, rarer than the leader's radio gaps (assumed 1 per 200 s).
  s.follower_gnss.dropout_rate_hz = std::max(s.follower_gnss.dropout_rate_hz, 1.0 / 200.0);
  // Clock: GPS time mapped through the receiver's serial link (lower envelope of rx - iTOW,
  // dock_onboard's TowClock): a few ms off, common to both receivers (assumed 1 sigma 3 ms).
  const double gnss_offset = rng.normal(0.0, 0.003);
  s.leader_gnss.stamp_offset_s = gnss_offset;
  s.follower_gnss.stamp_offset_s = gnss_offset;
  // IMU + attitude: MAVLink TIMESYNC leaves ~1-2 ms (PX4 timesync filter; assumed 1 sigma 2 ms),
  // densities and biases of one unit drawn around the datasheet-based nominal values.
  s.imu.stamp_offset_s = rng.normal(0.0, 0.002);
  s.imu.accel_sigma_mps2 = around(s.imu.accel_sigma_mps2, 0.7, 1.5);
  s.imu.gyro_sigma_rps = around(s.imu.gyro_sigma_rps, 0.7, 1.5);
  s.imu.gyro_bias_rps = around(s.imu.gyro_bias_rps, 0.5, 2.0);
  s.imu.accel_bias_mps2 = around(s.imu.accel_bias_mps2, 0.5, 2.0);
  s.imu.att_sigma_rad = around(s.imu.att_sigma_rad, 0.7, 1.5);
  s.imu.attitude_from_gyro = true;
  // Camera timing: uvcvideo stamps a frame when its first USB packet arrives (after the
  // exposure, during the readout): 5-25 ms late for a 30 fps UVC camera, not corrected by
  // dock_onboard, which takes the driver's stamp as the capture time; ~1 ms jitter (USB
  // microframes + IRQ latency). Rolling shutter: ~25 ms readout of a 30 fps sensor (assumed,
  // typical of OV/AR UVC modules).
  s.camera.latency_s = around(s.camera.latency_s, 0.75, 1.5);
  s.camera.stamp_bias_s = rng.uniform(0.005, 0.025);
  s.camera.stamp_jitter_s = 0.001;
  s.camera.readout_s = 0.025;
  // Geometric mode: corner noise of the real detector on a blurred, compressed image (x1-2).
  s.noise.camera_sigma_px = around(s.noise.camera_sigma_px, 1.0, 2.0);
  // Strain gauge: the unit's noise and the props' vibration at the arm (assumed x0.8-1.5 and
  // x0.5-2 of the nominal).
  s.gauge.noise_sigma_n = around(s.gauge.noise_sigma_n, 0.8, 1.5);
  s.gauge.vibration_amp_n = around(s.gauge.vibration_amp_n, 0.5, 2.0);
}

CameraRealism camera_realism(const Scenario& s, world::Rng rng) {
  CameraRealism c;
  if (s.sensors != SensorProfile::kRealistic) return c;
  c.enabled = true;
  // A 90 deg M12 lens has visible barrel distortion (k1 ~ -0.1 at this focal length; OpenCV
  // plumb-bob); the unit's own coefficients drawn around it.
  c.dist = {rng.normal(-0.10, 0.02), rng.normal(0.02, 0.005), 0.0, 0.0, 0.0};
  // Backlit sky: the camera looks up at the tag against the sky, auto exposure meters the
  // bright background, so the plate is under-exposed (gain 0.55-0.85) and the sky near clipping.
  c.effects.gain = rng.uniform(0.55, 0.85);
  c.effects.sky_top = 255.0 / c.effects.gain;  // clips at the top of the image
  c.effects.sky_bottom = 215.0 / c.effects.gain;
  c.effects.gain_drift_amplitude = 0.05;  // auto exposure hunting (assumed)
  c.effects.gain_drift_period_s = 7.0;
  // Exposure under that sky: 2-8 ms; motion blur over it.
  c.effects.exposure_s = rng.uniform(0.002, 0.008);
  c.effects.motion_blur_subframes = 4;
  c.effects.noise_sigma = rng.uniform(2.0, 4.0);  // more gain noise in the darker plate
  c.mjpg_quality = static_cast<int>(rng.uniform(70.0, 90.0));  // UVC MJPG at 640x480@30
  return c;
}

perception::CameraCalibration world_calibration(const CameraRealism& cr) {
  perception::CameraCalibration c = bench_calibration();
  if (cr.enabled) c.dist = cr.dist;
  return c;
}

}  // namespace airdock::bench

namespace airdock::bench {

void MjpgRoundtrip::apply(cv::Mat& gray, int quality) {
  if (quality <= 0 || gray.empty()) return;  // imencode asserts on an empty frame
  if (!cv::imencode(".jpg", gray, jpeg_, {cv::IMWRITE_JPEG_QUALITY, quality})) return;
  // imdecode with a destination decodes into decoded_'s memory when its size and type already
  // match (Mat::create); on failure it releases decoded_, and gray is left as it was.
  cv::imdecode(jpeg_, cv::IMREAD_GRAYSCALE, &decoded_);
  if (decoded_.empty() || decoded_.size() != gray.size()) return;
  cv::swap(gray, decoded_);
}

namespace {
perception::RigidPose advance(const perception::RigidPose& p, const camera::Twist& tw, double dt) {
  perception::RigidPose q = p;
  q.p += tw.v_W_mps * dt;
  const Eigen::Vector3d w = tw.w_W_radps * dt;
  if (w.norm() > 1e-12) q.R = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * p.R;
  return q;
}
}  // namespace

camera::GeometricObservation rolling_shutter_corners(const camera::SyntheticCamera& cam,
                                                     const perception::RigidPose& camera_W_C,
                                                     const camera::Twist& cam_twist,
                                                     const perception::RigidPose& tag_W_T,
                                                     const camera::Twist& tag_twist, micros_t t_us,
                                                     double sigma_px, double readout_s) {
  camera::GeometricObservation o = cam.project_corners(camera_W_C, tag_W_T, t_us, sigma_px);
  if (readout_s <= 0.0 || !o.in_view) return o;
  const double rows = cam.calibration().height_px;
  for (int i = 0; i < 4; ++i) {
    const double dt = (o.corners_true_px[i].y() / rows - 0.5) * readout_s;
    const auto moved = cam.project_corners(advance(camera_W_C, cam_twist, dt),
                                           advance(tag_W_T, tag_twist, dt), t_us, 0.0);
    if (!moved.in_view) return moved;  // the corner left the image during the readout
    const Eigen::Vector2d shift = moved.corners_true_px[i] - o.corners_true_px[i];
    o.corners_px[i] += shift;
    o.corners_true_px[i] += shift;
  }
  return o;
}

}  // namespace airdock::bench
