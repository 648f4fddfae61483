// SPDX-License-Identifier: MIT
#include "airdock/app/flight_mcap.hpp"

#include <cmath>
#include <filesystem>
#include <numbers>
#include <utility>

#include "airdock/app/frame_tags.hpp"
#include "airdock/io/foxglove_json.hpp"
#include "airdock/le_bytes.hpp"

namespace airdock::app {

namespace fx = io::foxglove;
using io::mcap::McapError;
using io::mcap::McapWriter;

namespace {
std::uint64_t ns(micros_t t_us) {
  return t_us > 0 ? static_cast<std::uint64_t>(t_us) * 1000U : 0U;
}
fx::Vec3 v3(const core::Vec3& v) {
  return {v.x(), v.y(), v.z()};
}
fx::Quat yaw_quat(double yaw) {
  return {std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)};
}
// Bar axis along the platform's x (bar_yaw) in the horizontal plane: a cylinder's axis is its z,
// so tilt z onto the bar heading (yaw about down, then 90 deg about y).
fx::Quat bar_axis_quat(double bar_yaw) {
  const double cy = std::cos(bar_yaw / 2), sy = std::sin(bar_yaw / 2);
  const double c = std::cos(std::numbers::pi / 4), s = std::sin(std::numbers::pi / 4);
  // q = q_yaw * q_pitch(90 deg)
  return {cy * c, -sy * s, cy * s, sy * c};
}
constexpr std::string_view kEstimatorNums[] = {
    "p_n",          "p_e",          "p_d",    "v_n",    "v_e",    "v_d",          "yaw",
    "drag_n",       "drag_e",       "drag_d", "wind_n", "wind_e", "wind_d",       "bar_n",
    "bar_e",        "bar_d",        "bar_vn", "bar_ve", "bar_vd", "deflection_n", "deflection_e",
    "deflection_d", "hover_thrust", "att_qw", "att_qx", "att_qy", "att_qz"};
constexpr std::string_view kEstimatorBools[] = {"leader_ok", "have_prediction"};
constexpr std::string_view kPlannerNums[] = {
    "ref_n", "ref_e", "ref_d", "ref_vn",     "ref_ve",    "ref_vd", "aim_n",
    "aim_e", "aim_d", "tf_s",  "search_T_s", "keepout_m", "plan_id"};
constexpr std::string_view kPlannerStrings[] = {"replan", "plan_error"};
constexpr std::string_view kPlannerBools[] = {"have_plan", "plan_valid", "escape"};
constexpr std::string_view kMissionNums[] = {
    "phase_code", "control_code", "attempt", "qw", "qx", "qy", "qz", "thrust", "bytes_out"};
constexpr std::string_view kMissionStrings[] = {"phase", "control", "cause", "link"};
constexpr std::string_view kMissionBools[] = {"sent", "disarm", "takeover", "link_lost",
                                              "terminal_rise"};
constexpr std::string_view kGateNums[] = {"state_code", "command_code", "frames_out",
                                          "gate_n",     "gate_e",       "gate_d"};
constexpr std::string_view kGateStrings[] = {"state", "command"};
constexpr std::string_view kTimesyncNums[] = {"offset_us",
                                              "rtt_us",
                                              "rejected",
                                              "autopilot_boot_monotonic_us",
                                              "autopilot_time_boot_ms",
                                              "autopilot_unix_at_boot_us",
                                              "signing_accepted",
                                              "signing_refused_unsigned",
                                              "signing_refused_bad_signature",
                                              "signing_refused_replayed",
                                              "signing_refused_stale",
                                              "commands_refused_foreign_id"};
constexpr std::string_view kTimesyncBools[] = {"valid"};
}  // namespace

std::vector<std::uint8_t> encode_wall_clock(std::int64_t unix_us) {
  std::vector<std::uint8_t> b;
  le::put(b, static_cast<std::uint64_t>(unix_us), 8);
  return b;
}

std::optional<std::int64_t> decode_wall_clock(std::span<const std::uint8_t> b) {
  if (b.size() != 8) return std::nullopt;
  return static_cast<std::int64_t>(le::get(b, 0, 8));
}

Expected<FlightMcap, McapError> FlightMcap::open(const std::string& path,
                                                 const std::string& config_text) {
  auto w = McapWriter::open(path, {});
  if (!w) return unexpected(w.error());
  return FlightMcap(std::move(*w), config_text);
}

FlightMcap FlightMcap::in_memory(const std::string& config_text) {
  return FlightMcap(McapWriter::in_memory({}), config_text);
}

FlightMcap::FlightMcap(McapWriter w, const std::string& config_text) : w_(std::move(w)) {
  auto schema = [&](const fx::SchemaText& s) {
    return w_.add_schema(s.name, "jsonschema", s.json_schema);
  };
  const auto tf = schema(fx::kFrameTransform), pose = schema(fx::kPoseInFrame),
             scene = schema(fx::kSceneUpdate), image = schema(fx::kRawImage),
             log = schema(fx::kLog);
  auto own = [&](std::string_view title, std::span<const std::string_view> n,
                 std::span<const std::string_view> s, std::span<const std::string_view> b) {
    return w_.add_schema(title, "jsonschema", fx::object_schema(title, n, s, b));
  };
  const io::mcap::StringMap ned{{"frame", "world_ned (local NED about the configured origin)"}};
  tf_ = w_.add_channel(tf, "/tf", "json");
  pose_ = w_.add_channel(pose, "/follower/pose", "json", ned);
  leader_ = w_.add_channel(pose, "/leader/estimate", "json", ned);
  aim_ = w_.add_channel(pose, "/plan/aim", "json", ned);
  ref_ = w_.add_channel(pose, "/plan/reference", "json", ned);
  scene_ = w_.add_channel(scene, "/scene", "json", ned);
  image_ = w_.add_channel(image, "/camera/image", "json");
  log_ = w_.add_channel(log, "/operator", "json");
  estimator_ = w_.add_channel(own("airdock.Estimator", kEstimatorNums, {}, kEstimatorBools),
                              "/estimator", "json", ned);
  planner_ = w_.add_channel(own("airdock.Planner", kPlannerNums, kPlannerStrings, kPlannerBools),
                            "/planner", "json", ned);
  mission_ = w_.add_channel(own("airdock.Mission", kMissionNums, kMissionStrings, kMissionBools),
                            "/mission", "json");
  gate_ = w_.add_channel(own("airdock.Gate", kGateNums, kGateStrings, {}), "/gate", "json", ned);
  timesync_ = w_.add_channel(own("airdock.TimeLink", kTimesyncNums, {}, kTimesyncBools),
                             "/timesync", "json");
  if (!w_.write_metadata("airdock.config", {{"yaml", config_text}})) ok_ = false;
  if (auto c = parse_config(config_text)) bar_yaw_rad_ = c->stack.bar_yaw_rad;
}

void FlightMcap::put(std::uint16_t ch, micros_t t_us, const std::string& json) {
  if (!w_.write_message(ch, ns(t_us), json)) ok_ = false;
}

void FlightMcap::on_record(const Record& r) {
  if (r.kind == RecordKind::WallClock) {
    if (auto u = decode_wall_clock(r.data); u && !wall_) wall_ = WallClockLink{r.t_us, *u};
  } else if (r.kind == RecordKind::CameraFrame) {
    frames_.push_back(r);
  }
}

void FlightMcap::put_images() {
  for (const Record& r : frames_) {
    if (auto f = decode_frame_record(r.data)) {
      const auto& m = f->image;
      if (m.stride_bytes == m.width && m.width > 0 && m.height > 0)
        put(image_, f->t_capture_us,
            fx::raw_image_mono8(
                ns(f->t_capture_us), "camera", static_cast<std::uint32_t>(m.width),
                static_cast<std::uint32_t>(m.height),
                {m.data, static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height)}));
    }
  }
  frames_.clear();
}

void FlightMcap::on_tick(micros_t t, const TickResult& r, const OnboardCore& core) {
  const auto& d = r.out.diag;
  const std::uint64_t tn = ns(t);
  if (first_tick_us_ < 0) first_tick_us_ = t;
  last_tick_us_ = t;
  if (!static_tf_sent_) {
    put(tf_, t, fx::frame_transform(tn, "world_enu", "world_ned", {0, 0, 0}, fx::kEnuToNed));
    static_tf_sent_ = true;
  }
  const fx::Quat att{r.attitude.w(), r.attitude.x(), r.attitude.y(), r.attitude.z()};
  // Every tick: the signal channels (one message per CSV line).
  put(estimator_, t,
      fx::JsonObject()
          .num("p_n", d.p_hat_m.x())
          .num("p_e", d.p_hat_m.y())
          .num("p_d", d.p_hat_m.z())
          .num("v_n", d.v_hat_mps.x())
          .num("v_e", d.v_hat_mps.y())
          .num("v_d", d.v_hat_mps.z())
          .num("yaw", d.yaw_hat_rad)
          .num("drag_n", d.d_hat_mps2.x())
          .num("drag_e", d.d_hat_mps2.y())
          .num("drag_d", d.d_hat_mps2.z())
          .num("wind_n", d.wind_hat_mps.x())
          .num("wind_e", d.wind_hat_mps.y())
          .num("wind_d", d.wind_hat_mps.z())
          .num("bar_n", d.bar_now.p_m.x())
          .num("bar_e", d.bar_now.p_m.y())
          .num("bar_d", d.bar_now.p_m.z())
          .num("bar_vn", d.bar_now.v_mps.x())
          .num("bar_ve", d.bar_now.v_mps.y())
          .num("bar_vd", d.bar_now.v_mps.z())
          .num("deflection_n", d.deflection_hat_m.x())
          .num("deflection_e", d.deflection_hat_m.y())
          .num("deflection_d", d.deflection_hat_m.z())
          .num("hover_thrust", d.hover_thrust)
          .num("att_qw", att[0])
          .num("att_qx", att[1])
          .num("att_qy", att[2])
          .num("att_qz", att[3])
          .boolean("leader_ok", d.leader_ok)
          .boolean("have_prediction", d.have_prediction)
          .done());
  put(planner_, t,
      fx::JsonObject()
          .num("ref_n", d.ref.p_m.x())
          .num("ref_e", d.ref.p_m.y())
          .num("ref_d", d.ref.p_m.z())
          .num("ref_vn", d.ref.v_mps.x())
          .num("ref_ve", d.ref.v_mps.y())
          .num("ref_vd", d.ref.v_mps.z())
          .num("aim_n", d.bar_tf.p_m.x())
          .num("aim_e", d.bar_tf.p_m.y())
          .num("aim_d", d.bar_tf.p_m.z())
          .num("tf_s", d.have_plan ? to_seconds(d.plan.tf_us - t) : std::nan(""))
          .num("search_T_s", d.last_search_T_s)
          .num("keepout_m", d.have_plan ? d.plan.keepout_m : std::nan(""))
          .num("plan_id", d.plan.id)
          .str("replan", core::to_string(d.last_replan))
          .str("plan_error", core::to_string(d.last_plan_error))
          .boolean("have_plan", d.have_plan)
          .boolean("plan_valid", d.plan_valid)
          .boolean("escape", d.plan.escape)
          .done());
  put(mission_, t,
      fx::JsonObject()
          .num("phase_code", static_cast<int>(r.out.phase))
          .num("control_code", static_cast<int>(r.out.control))
          .num("attempt", d.attempt)
          .num("qw", r.q[0])
          .num("qx", r.q[1])
          .num("qy", r.q[2])
          .num("qz", r.q[3])
          .num("thrust", r.thrust)
          .num("bytes_out", static_cast<double>(r.to_autopilot.size()))
          .str("phase", core::to_string(r.out.phase))
          .str("control", core::to_string(r.out.control))
          .str("cause", core::to_string(d.cause))
          .str("link", io::autopilot::to_string(r.link_state))
          .boolean("sent", r.sent_setpoint)
          .boolean("disarm", r.out.request_disarm)
          .boolean("takeover", r.events.pilot_takeover)
          .boolean("link_lost", r.events.link_lost)
          .boolean("terminal_rise", r.out.terminal_rise)
          .done());
  put(gate_, t,
      fx::JsonObject()
          .num("state_code", static_cast<int>(r.gate_state))
          .num("command_code", static_cast<int>(r.out.gate_command))
          .num("frames_out", static_cast<double>(r.to_gate.size()))
          .num("gate_n", d.gate_point_m.x())
          .num("gate_e", d.gate_point_m.y())
          .num("gate_d", d.gate_point_m.z())
          .str("state", core::to_string(r.gate_state))
          .str("command", core::to_string(r.out.gate_command))
          .done());
  for (const auto& m : r.operator_messages) {
    const bool warn = m.find("abort") != std::string::npos ||
                      m.find("took over") != std::string::npos ||
                      m.find("refused") != std::string::npos;
    put(log_, t, fx::log_message(tn, warn ? 3 : 2, "airdock", m));
  }
  // 50 Hz: poses and the follower's transform (the bench's log rate).
  if (t >= next_pose_us_) {
    next_pose_us_ = t + 20'000;
    put(tf_, t, fx::frame_transform(tn, "world_ned", "follower", v3(d.p_hat_m), att));
    put(pose_, t, fx::pose_in_frame(tn, "world_ned", v3(d.p_hat_m), att));
    put(leader_, t, fx::pose_in_frame(tn, "world_ned", v3(d.bar_now.p_m), yaw_quat(bar_yaw_rad_)));
    if (d.have_plan)
      put(aim_, t, fx::pose_in_frame(tn, "world_ned", v3(d.bar_tf.p_m), yaw_quat(bar_yaw_rad_)));
    put(ref_, t, fx::pose_in_frame(tn, "world_ned", v3(d.ref.p_m), yaw_quat(d.ref.yaw_rad)));
    const auto& ts = core.timesync();
    const auto& ac = core.autopilot_clock();
    const auto& sc = core.security();
    put(timesync_, t,
        fx::JsonObject()
            .num("offset_us", ts.valid() ? static_cast<double>(ts.offset_us()) : std::nan(""))
            .num("rtt_us", static_cast<double>(ts.last_rtt_us()))
            .num("rejected", ts.rejected())
            .num("autopilot_boot_monotonic_us",
                 ac.have_boot() ? static_cast<double>(ac.boot_local_us) : std::nan(""))
            .num("autopilot_time_boot_ms", ac.last_time_boot_ms)
            .num("autopilot_unix_at_boot_us",
                 ac.unix_at_boot_us != 0 ? static_cast<double>(ac.unix_at_boot_us) : std::nan(""))
            .num("signing_accepted", static_cast<double>(sc.accepted))
            .num("signing_refused_unsigned", static_cast<double>(sc.unsigned_frames))
            .num("signing_refused_bad_signature", static_cast<double>(sc.bad_signature))
            .num("signing_refused_replayed", static_cast<double>(sc.replayed))
            .num("signing_refused_stale", static_cast<double>(sc.stale))
            .num("commands_refused_foreign_id", static_cast<double>(sc.foreign_id))
            .boolean("valid", ts.valid())
            .done());
  }
  // 10 Hz: the 3D scene (bar, gate, the planned path from now to T_f).
  if (t >= next_scene_us_) {
    next_scene_us_ = t + 100'000;
    std::vector<fx::Entity> es;
    fx::Entity bar{"bar", "world_ned", {}, {}, {}};
    if (d.leader_ok || d.have_prediction)
      bar.cylinders.push_back(fx::cylinder(v3(d.bar_now.p_m), bar_axis_quat(bar_yaw_rad_),
                                           {0.03, 0.03, 1.0}, {0.9, 0.6, 0.1, 1.0}));
    es.push_back(std::move(bar));
    fx::Entity gate{"gate", "world_ned", {}, {}, {}};
    gate.cubes.push_back(fx::cube(v3(d.gate_point_m), yaw_quat(d.yaw_hat_rad), {0.25, 0.1, 0.05},
                                  r.gate_state == core::GateState::kClosed
                                      ? fx::Rgba{0.1, 0.8, 0.1, 0.9}
                                      : fx::Rgba{0.2, 0.4, 0.9, 0.9}));
    es.push_back(std::move(gate));
    fx::Entity path{"plan", "world_ned", {}, {}, {}};
    if (d.have_plan && d.plan.tf_us > t) {
      std::vector<fx::Vec3> pts;
      const micros_t step = std::max<micros_t>((d.plan.tf_us - t) / 40, 10'000);
      for (micros_t s = t; s <= d.plan.tf_us; s += step) pts.push_back(v3(d.plan.sample(s).p_m));
      pts.push_back(v3(d.plan.sample(d.plan.tf_us).p_m));
      path.lines.push_back(fx::line_strip(pts, 0.02, {0.1, 0.9, 0.3, 1.0}));
    }
    es.push_back(std::move(path));
    put(scene_, t, fx::scene_update(tn, es));
  }
  put_images();  // the frames received before this tick, after its own messages (header)
}

Expected<void, McapError> FlightMcap::close(const OnboardCore& core) {
  put_images();  // frames received after the last tick
  io::mcap::StringMap m;
  auto num = [](auto v) { return std::to_string(v); };
  m["clock"] = "log_time = CLOCK_MONOTONIC of the companion, ns";
  if (first_tick_us_ >= 0) {
    m["first_tick_monotonic_us"] = num(first_tick_us_);
    m["last_tick_monotonic_us"] = num(last_tick_us_);
  }
  if (wall_) {
    m["unix_us_at_monotonic_us"] = num(wall_->unix_us) + " at " + num(wall_->monotonic_us);
    m["unix_minus_monotonic_us"] = num(wall_->unix_us - wall_->monotonic_us);
  }
  const auto& ts = core.timesync();
  if (ts.valid()) {
    m["timesync_offset_us"] = num(ts.offset_us());
    m["timesync_meaning"] = "autopilot_time_us = monotonic_us + timesync_offset_us";
  }
  const auto& ac = core.autopilot_clock();
  if (ac.have_boot()) m["autopilot_boot_monotonic_us"] = num(ac.boot_local_us);
  if (ac.unix_at_boot_us != 0) m["autopilot_unix_at_boot_us"] = num(ac.unix_at_boot_us);
  if (!w_.write_metadata("airdock.time_link", m)) ok_ = false;
  auto c = w_.close();
  if (!c) return c;
  if (!ok_) return unexpected(McapError::WriteFailed);
  return {};
}

io::plot::PlotCsvSpec onboard_plot_spec() {
  io::plot::PlotCsvSpec s;
  s.time_column = "t_us";
  s.time_scale = 1e-6;
  auto names = [](auto count, auto to_str) {
    std::vector<std::string> v;
    for (int i = 0; i < static_cast<int>(count); ++i) v.emplace_back(to_str(i));
    return v;
  };
  s.codes["phase"] = names(core::MissionPhase::kCount, [](int i) {
    return core::to_string(static_cast<core::MissionPhase>(i));
  });
  s.codes["control"] = names(core::ControlMode::kCount, [](int i) {
    return core::to_string(static_cast<core::ControlMode>(i));
  });
  s.codes["gate_cmd"] = names(core::GateCommand::kCount, [](int i) {
    return core::to_string(static_cast<core::GateCommand>(i));
  });
  s.codes["link"] =
      names(static_cast<int>(io::autopilot::Sequencer::State::LinkLost) + 1, [](int i) {
        return io::autopilot::to_string(static_cast<io::autopilot::Sequencer::State>(i));
      });
  s.drop = {"fnv_out", "fnv_gate"};
  return s;
}

Expected<FlightPlotCsv, McapError> FlightPlotCsv::open(const std::string& dir) {
  FlightPlotCsv p;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  p.numeric_ = std::fopen((dir + "/signals.csv").c_str(), "w");
  p.events_ = std::fopen((dir + "/events.csv").c_str(), "w");
  if (p.numeric_ == nullptr || p.events_ == nullptr) return unexpected(McapError::OpenFailed);
  p.plot_.emplace(onboard_plot_spec(), csv_header());
  std::fputs(p.plot_->numeric_header().c_str(), p.numeric_);
  std::fputs(io::plot::PlotCsv::events_header().c_str(), p.events_);
  return p;
}

FlightPlotCsv::FlightPlotCsv(FlightPlotCsv&& o) noexcept {
  *this = std::move(o);
}

FlightPlotCsv& FlightPlotCsv::operator=(FlightPlotCsv&& o) noexcept {
  if (this == &o) return *this;
  if (numeric_) std::fclose(numeric_);
  if (events_) std::fclose(events_);
  plot_ = std::move(o.plot_);
  numeric_ = std::exchange(o.numeric_, nullptr);
  events_ = std::exchange(o.events_, nullptr);
  return *this;
}

FlightPlotCsv::~FlightPlotCsv() {
  if (numeric_) std::fclose(numeric_);
  if (events_) std::fclose(events_);
}

void FlightPlotCsv::on_tick(const std::string& line, micros_t t_us, const TickResult& res) {
  if (!plot_ || !numeric_ || !events_) return;
  num_buf_.clear();
  ev_buf_.clear();
  plot_->row(line, num_buf_, ev_buf_);
  for (const auto& m : res.operator_messages)
    plot_->event(static_cast<double>(t_us), "operator", m, ev_buf_);
  std::fputs(num_buf_.c_str(), numeric_);
  std::fputs(ev_buf_.c_str(), events_);
}

}  // namespace airdock::app
