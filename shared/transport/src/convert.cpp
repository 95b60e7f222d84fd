/// @file convert.cpp
/// @brief core <-> IDL conversions, field by field, and the size limits (see convert.hpp).

#include "convert.hpp"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <string>
#include <utility>

namespace clickgo::transport::detail {

namespace {

namespace m = ::clickgo::msg;
template <std::size_t N>
using Fixed = eprosima::fastrtps::fixed_string<N>;

/// The longest prefix of s of at most max_bytes that does not end inside a UTF-8 character.
std::string utf8Prefix(const std::string& s, std::size_t max_bytes) {
  if (s.size() <= max_bytes) {
    return s;
  }
  std::size_t n = max_bytes;
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) {
    --n;  // s[n] continues a character: cut before that character starts
  }
  return s.substr(0, n);
}

/// Bounded strings of the IDL: a longer text is cut at a character boundary on sending
/// (Fast DDS itself cuts a longer incoming string at the bound).
template <std::size_t N>
void setText(Fixed<N>& out, const std::string& in) {
  out = utf8Prefix(in, N);
}
template <std::size_t N>
std::string text(const Fixed<N>& in) {
  return in.to_string();
}
template <std::size_t N>
std::vector<Fixed<N>> texts(const std::vector<std::string>& in) {
  std::vector<Fixed<N>> out(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    setText(out[i], in[i]);
  }
  return out;
}
template <std::size_t N>
std::vector<std::string> texts(const std::vector<Fixed<N>>& in) {
  std::vector<std::string> out;
  out.reserve(in.size());
  for (const auto& s : in) {
    out.push_back(s.to_string());
  }
  return out;
}

m::Pose2D toIdl(const core::Pose2D& p) {
  m::Pose2D out;
  out.x_m(p.x_m);
  out.y_m(p.y_m);
  out.yaw_rad(p.yaw_rad);
  return out;
}

core::Pose2D fromIdl(const m::Pose2D& p) {
  return core::Pose2D{p.x_m(), p.y_m(), p.yaw_rad()};
}

std::vector<m::JointValue> toIdl(const core::JointValues& joints) {
  std::vector<m::JointValue> out;
  out.reserve(joints.size());
  for (const auto& [name, value] : joints) {
    m::JointValue j;
    setText(j.name(), name);
    j.value_deg(value);
    out.push_back(std::move(j));
  }
  return out;
}

core::JointValues fromIdl(const std::vector<m::JointValue>& joints) {
  core::JointValues out;
  for (const auto& j : joints) {
    out[text(j.name())] = j.value_deg();
  }
  return out;
}

/// Fails with a reason when a size exceeds its limit.
class LimitCheck {
 public:
  explicit LimitCheck(std::string* why) : why_(why) {}
  LimitCheck& size(const char* field, std::size_t n, std::size_t max) {
    if (ok_ && n > max) {
      ok_ = false;
      if (why_ != nullptr) {
        *why_ = std::string(field) + " has " + std::to_string(n) + " elements (limit " +
                std::to_string(max) + ")";
      }
    }
    return *this;
  }
  LimitCheck& joints(const char* field, const std::vector<m::JointValue>& joints,
                     std::size_t max_joints) {
    return size(field, joints.size(), max_joints);
  }
  /// A word of the contract that must parse ("navigating", "click").
  LimitCheck& word(const char* field, const std::string& s, bool known) {
    if (ok_ && !known) {
      ok_ = false;
      if (why_ != nullptr) {
        *why_ = std::string(field) + " '" + s + "' is not one of its words";
      }
    }
    return *this;
  }
  bool ok() const { return ok_; }

 private:
  std::string* why_;
  bool ok_ = true;
};

}  // namespace

// --- clickgo/robots -------------------------------------------------------------------------

void toIdl(const RobotAnnouncement& in, m::RobotAnnouncement* out) {
  setText(out->robot_id(), in.robot_id);
  setText(out->name(), in.name);
  setText(out->model(), in.model);
  out->capabilities(texts<Limits::kWordBytes>(in.capabilities));
}

void fromIdl(const m::RobotAnnouncement& in, RobotAnnouncement* out) {
  out->robot_id = text(in.robot_id());
  out->name = text(in.name());
  out->model = text(in.model());
  out->capabilities = texts(in.capabilities());
}

bool withinLimits(const m::RobotAnnouncement& in, std::string* why) {
  LimitCheck c(why);
  return c.size("capabilities", in.capabilities().size(), Limits::kMaxCapabilities).ok();
}

// --- clickgo/video --------------------------------------------------------------------------

namespace {

/// "jpeg" / "h264" from either spelling: the string itself in any case, or an enum name that
/// ends in JPEG / H264 (e.g. "ENCODING_H264"). Anything else is returned lower-cased.
std::string normalEncoding(const std::string& raw) {
  std::string lower;
  for (const char c : raw) {
    lower.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  const auto ends = [&](const std::string& tail) {
    return lower.size() >= tail.size() &&
           lower.compare(lower.size() - tail.size(), tail.size(), tail) == 0;
  };
  if (ends("jpeg")) {
    return "jpeg";
  }
  if (ends("h264")) {
    return "h264";
  }
  return lower;
}

}  // namespace

void toIdl(const VideoFrame& in, m::VideoFrame* out) {
  out->frame_id(in.frame_id);
  out->seq(in.seq);
  out->stamp_s(in.stamp_s);
  out->width_px(in.width_px);
  out->height_px(in.height_px);
  setText(out->encoding(), in.encoding);
  out->keyframe(in.keyframe);
  out->data(in.data);
  out->joints_deg(toIdl(in.joints_deg));
  out->odom_pose(toIdl(in.odom_pose));
  setText(out->video_note(), in.video_note);
}

void fromIdl(const m::VideoFrame& in, VideoFrame* out) {
  out->frame_id = in.frame_id();
  out->seq = in.seq();
  out->stamp_s = in.stamp_s();
  out->width_px = in.width_px();
  out->height_px = in.height_px();
  out->encoding = normalEncoding(text(in.encoding()));
  out->keyframe = in.keyframe();
  out->data = in.data();
  out->joints_deg = fromIdl(in.joints_deg());
  out->odom_pose = fromIdl(in.odom_pose());
  out->video_note = text(in.video_note());
}

bool withinLimits(const m::VideoFrame& in, std::string* why) {
  const std::string encoding = normalEncoding(text(in.encoding()));
  if (encoding != "jpeg" && encoding != "h264") {
    if (why != nullptr) {
      *why = "encoding '" + text(in.encoding()).substr(0, 16) + "' is neither jpeg nor h264";
    }
    return false;
  }
  return LimitCheck(why)
      .size("data", in.data().size(), Limits::kMaxVideoBytes)
      .joints("joints_deg", in.joints_deg(), Limits::kMaxJoints)
      .ok();
}

// --- clickgo/robot_description --------------------------------------------------------------

void toIdl(const RobotDescription& in, m::RobotDescription* out) {
  const core::RobotConfig& r = in.robot;
  setText(out->robot_id(), in.robot_id);
  setText(out->name(), r.name);
  std::vector<m::Point2D> footprint;
  footprint.reserve(r.footprint_m.size());
  for (const auto& v : r.footprint_m) {
    m::Point2D p;
    p.x_m(v.x());
    p.y_m(v.y());
    footprint.push_back(p);
  }
  out->footprint_m(std::move(footprint));
  out->max_speed_mps(r.max_speed_mps);
  out->max_turn_rate_dps(r.max_turn_rate_dps);
  out->max_accel_mps2(r.max_accel_mps2);
  m::CameraIntrinsics cam;
  setText(cam.camera_name(), r.camera.camera_name);
  cam.width_px(r.camera.width_px);
  cam.height_px(r.camera.height_px);
  cam.fx(r.camera.fx);
  cam.fy(r.camera.fy);
  cam.cx(r.camera.cx);
  cam.cy(r.camera.cy);
  cam.distortion(r.camera.distortion);
  out->camera(std::move(cam));
  std::vector<m::DhRow> chain;
  chain.reserve(r.chain.size());
  for (const auto& row : r.chain) {
    m::DhRow d;
    d.has_joint(row.joint.has_value());
    setText(d.joint(), row.joint.value_or(""));
    d.theta_deg(row.theta_deg);
    d.d_m(row.d_m);
    d.a_m(row.a_m);
    d.alpha_deg(row.alpha_deg);
    chain.push_back(std::move(d));
  }
  out->chain(std::move(chain));
  out->optical_axes(texts<Limits::kAxisBytes>(
      std::vector<std::string>(r.optical_axes.begin(), r.optical_axes.end())));
  out->joints_deg(toIdl(r.joints_deg));
  std::vector<m::JointLimit> limits;
  for (const auto& [name, range] : r.joint_limits_deg) {
    m::JointLimit l;
    setText(l.name(), name);
    l.min_deg(range.first);
    l.max_deg(range.second);
    limits.push_back(std::move(l));
  }
  out->joint_limits_deg(std::move(limits));
  out->max_range_m(r.max_range_m);
  m::LidarConfig lidar;
  lidar.x_m(r.lidar.x_m);
  lidar.y_m(r.lidar.y_m);
  lidar.z_m(r.lidar.z_m);
  lidar.yaw_deg(r.lidar.yaw_deg);
  lidar.range_max_m(r.lidar.range_max_m);
  lidar.beams(r.lidar.beams);
  out->lidar(lidar);
}

void fromIdl(const m::RobotDescription& in, RobotDescription* out) {
  core::RobotConfig& r = out->robot;
  out->robot_id = text(in.robot_id());
  r.name = text(in.name());
  r.footprint_m.clear();
  for (const auto& p : in.footprint_m()) {
    r.footprint_m.emplace_back(p.x_m(), p.y_m());
  }
  r.max_speed_mps = in.max_speed_mps();
  r.max_turn_rate_dps = in.max_turn_rate_dps();
  r.max_accel_mps2 = in.max_accel_mps2();
  r.calibration_file.clear();
  const m::CameraIntrinsics& cam = in.camera();
  r.camera.camera_name = text(cam.camera_name());
  r.camera.width_px = cam.width_px();
  r.camera.height_px = cam.height_px();
  r.camera.fx = cam.fx();
  r.camera.fy = cam.fy();
  r.camera.cx = cam.cx();
  r.camera.cy = cam.cy();
  r.camera.distortion = cam.distortion();
  r.chain.clear();
  for (const auto& d : in.chain()) {
    core::DhRow row;
    if (d.has_joint()) {
      row.joint = text(d.joint());
    }
    row.theta_deg = d.theta_deg();
    row.d_m = d.d_m();
    row.a_m = d.a_m();
    row.alpha_deg = d.alpha_deg();
    r.chain.push_back(row);
  }
  // Missing entries stay empty (and are refused by core::opticalRotation on use).
  r.optical_axes = {};
  for (std::size_t i = 0; i < r.optical_axes.size() && i < in.optical_axes().size(); ++i) {
    r.optical_axes[i] = text(in.optical_axes()[i]);
  }
  r.joints_deg = fromIdl(in.joints_deg());
  r.joint_limits_deg.clear();
  for (const auto& l : in.joint_limits_deg()) {
    r.joint_limits_deg[text(l.name())] = {l.min_deg(), l.max_deg()};
  }
  r.max_range_m = in.max_range_m();
  const m::LidarConfig& lidar = in.lidar();
  r.lidar.x_m = lidar.x_m();
  r.lidar.y_m = lidar.y_m();
  r.lidar.z_m = lidar.z_m();
  r.lidar.yaw_deg = lidar.yaw_deg();
  r.lidar.range_max_m = lidar.range_max_m();
  r.lidar.beams = lidar.beams();
}

bool withinLimits(const m::RobotDescription& in, std::string* why) {
  LimitCheck c(why);
  c.size("footprint_m", in.footprint_m().size(), Limits::kMaxFootprintVertices)
      .size("chain", in.chain().size(), Limits::kMaxDescriptionItems)
      .joints("joints_deg", in.joints_deg(), Limits::kMaxDescriptionItems)
      .size("joint_limits_deg", in.joint_limits_deg().size(), Limits::kMaxDescriptionItems)
      .size("optical_axes", in.optical_axes().size(), 3);
  return c.ok();
}

// --- clickgo/odometry, clickgo/scan ---------------------------------------------------------

void toIdl(const Odometry& in, m::Odometry* out) {
  out->stamp_s(in.stamp_s);
  out->pose(toIdl(in.pose));
  out->v_mps(in.v_mps);
  out->w_radps(in.w_radps);
}

void fromIdl(const m::Odometry& in, Odometry* out) {
  out->stamp_s = in.stamp_s();
  out->pose = fromIdl(in.pose());
  out->v_mps = in.v_mps();
  out->w_radps = in.w_radps();
}

bool withinLimits(const m::Odometry& /*in*/, std::string* /*why*/) {
  return true;
}

void toIdl(const Scan& in, m::Scan* out) {
  out->stamp_s(in.stamp_s);
  out->angles_rad(in.angles_rad);
  out->ranges_m(in.ranges_m);
  out->range_max_m(in.range_max_m);
  out->sensor_pose(toIdl(in.sensor_pose));
  out->odom_pose(toIdl(in.odom_pose));
}

void fromIdl(const m::Scan& in, Scan* out) {
  out->stamp_s = in.stamp_s();
  out->angles_rad = in.angles_rad();
  out->ranges_m = in.ranges_m();
  out->range_max_m = in.range_max_m();
  out->sensor_pose = fromIdl(in.sensor_pose());
  out->odom_pose = fromIdl(in.odom_pose());
}

bool withinLimits(const m::Scan& in, std::string* why) {
  return LimitCheck(why)
      .size("angles_rad", in.angles_rad().size(), Limits::kMaxBeams)
      .size("ranges_m", in.ranges_m().size(), Limits::kMaxBeams)
      .ok();
}

// --- clickgo/nav_status, clickgo/path -------------------------------------------------------

void toIdl(const NavStatus& in, m::NavStatus* out) {
  out->stamp_s(in.stamp_s);
  out->goal_id(in.goal_id);
  setText(out->state(), core::navStateName(in.state));
  setText(out->reason(), in.reason);
  setText(out->refusal(), in.refusal);
  out->goal(toIdl(in.goal));
  out->distance_left_m(in.distance_left_m);
  setText(out->mode(), core::controlModeName(in.mode));
  setText(out->controller_id(), in.controller_id);
  setText(out->controller_participant(), in.controller_participant);
  setText(out->refused_participant(), in.refused_participant);
}

void fromIdl(const m::NavStatus& in, NavStatus* out) {
  out->stamp_s = in.stamp_s();
  out->goal_id = in.goal_id();
  // withinLimits() has checked that both words parse.
  out->state = core::parseNavState(in.state().c_str()).value_or(core::NavState::idle);
  out->reason = text(in.reason());
  out->refusal = text(in.refusal());
  out->goal = fromIdl(in.goal());
  out->distance_left_m = in.distance_left_m();
  out->mode = core::parseControlMode(in.mode().c_str()).value_or(core::ControlMode::click);
  out->controller_id = text(in.controller_id());
  out->controller_participant = text(in.controller_participant());
  out->refused_participant = text(in.refused_participant());
}

bool withinLimits(const m::NavStatus& in, std::string* why) {
  return LimitCheck(why)
      .word("state", text(in.state()), core::parseNavState(in.state().c_str()).has_value())
      .word("mode", text(in.mode()), core::parseControlMode(in.mode().c_str()).has_value())
      .ok();
}

void toIdl(const Path& in, m::Path* out) {
  out->stamp_s(in.stamp_s);
  out->goal_id(in.goal_id);
  std::vector<m::Pose2D> poses;
  poses.reserve(in.poses.size());
  for (const auto& p : in.poses) {
    poses.push_back(toIdl(p));
  }
  out->poses(std::move(poses));
}

void fromIdl(const m::Path& in, Path* out) {
  out->stamp_s = in.stamp_s();
  out->goal_id = in.goal_id();
  out->poses.clear();
  out->poses.reserve(in.poses().size());
  for (const auto& p : in.poses()) {
    out->poses.push_back(fromIdl(p));
  }
}

bool withinLimits(const m::Path& in, std::string* why) {
  return LimitCheck(why).size("poses", in.poses().size(), Limits::kMaxPathPoses).ok();
}

// --- commands -------------------------------------------------------------------------------

void toIdl(const CmdVelocity& in, m::CmdVelocity* out) {
  out->stamp_s(in.stamp_s);
  out->seq(in.seq);
  out->v_mps(in.v_mps);
  out->w_radps(in.w_radps);
  out->deadman(in.deadman);
}

void fromIdl(const m::CmdVelocity& in, CmdVelocity* out) {
  out->stamp_s = in.stamp_s();
  out->seq = in.seq();
  out->v_mps = in.v_mps();
  out->w_radps = in.w_radps();
  out->deadman = in.deadman();
}

bool withinLimits(const m::CmdVelocity& /*in*/, std::string* /*why*/) {
  return true;
}

void toIdl(const CmdGoal& in, m::CmdGoal* out) {
  out->stamp_s(in.stamp_s);
  out->goal_id(in.goal_id);
  out->frame_id(in.frame_id);
  out->u_px(in.u_px);
  out->v_px(in.v_px);
  out->has_heading(in.has_heading);
  out->heading_rad(in.heading_rad);
}

void fromIdl(const m::CmdGoal& in, CmdGoal* out) {
  out->stamp_s = in.stamp_s();
  out->goal_id = in.goal_id();
  out->frame_id = in.frame_id();
  out->u_px = in.u_px();
  out->v_px = in.v_px();
  out->has_heading = in.has_heading();
  out->heading_rad = in.heading_rad();
}

bool withinLimits(const m::CmdGoal& /*in*/, std::string* /*why*/) {
  return true;
}

void toIdl(const CmdControl& in, m::CmdControl* out) {
  out->stamp_s(in.stamp_s);
  out->seq(in.seq);
  out->command(static_cast<std::uint8_t>(in.command));
  setText(out->mode(), in.mode);
  out->joints_deg(toIdl(in.joints_deg));
}

void fromIdl(const m::CmdControl& in, CmdControl* out) {
  out->stamp_s = in.stamp_s();
  out->seq = in.seq();
  // Unknown command values are delivered as they are; the agent refuses them.
  out->command = static_cast<CmdControl::Command>(in.command());
  out->mode = text(in.mode());
  out->joints_deg = fromIdl(in.joints_deg());
}

bool withinLimits(const m::CmdControl& in, std::string* why) {
  return LimitCheck(why).joints("joints_deg", in.joints_deg(), Limits::kMaxJoints).ok();
}

void toIdl(const Heartbeat& in, m::Heartbeat* out) {
  setText(out->sender_id(), in.sender_id);
  out->seq(in.seq);
  out->send_stamp_s(in.send_stamp_s);
  out->echo_seq(in.echo_seq);
  out->echo_send_stamp_s(in.echo_send_stamp_s);
  out->echo_receive_stamp_s(in.echo_receive_stamp_s);
}

void fromIdl(const m::Heartbeat& in, Heartbeat* out) {
  out->sender_id = text(in.sender_id());
  out->seq = in.seq();
  out->send_stamp_s = in.send_stamp_s();
  out->echo_seq = in.echo_seq();
  out->echo_send_stamp_s = in.echo_send_stamp_s();
  out->echo_receive_stamp_s = in.echo_receive_stamp_s();
}

bool withinLimits(const m::Heartbeat& in, std::string* why) {
  (void)in;
  (void)why;
  return true;  // only bounded strings: Fast DDS cuts them at the bound
}

void toIdl(const LinkReport& in, m::LinkReport* out) {
  out->stamp_s(in.stamp_s);
  out->seq(in.seq);
  out->window_s(in.window_s);
  out->frames_received(in.frames_received);
  out->first_frame_id(in.first_frame_id);
  out->last_frame_id(in.last_frame_id);
  out->bytes_received(in.bytes_received);
  out->delay_p50_ms(in.delay_p50_ms);
  out->jitter_ms(in.jitter_ms);
  out->rtt_ms(in.rtt_ms);
  out->keyframe_request(in.keyframe_request);
}

void fromIdl(const m::LinkReport& in, LinkReport* out) {
  out->stamp_s = in.stamp_s();
  out->seq = in.seq();
  out->window_s = in.window_s();
  out->frames_received = in.frames_received();
  out->first_frame_id = in.first_frame_id();
  out->last_frame_id = in.last_frame_id();
  out->bytes_received = in.bytes_received();
  out->delay_p50_ms = in.delay_p50_ms();
  out->jitter_ms = in.jitter_ms();
  out->rtt_ms = in.rtt_ms();
  out->keyframe_request = in.keyframe_request();
}

bool withinLimits(const m::LinkReport& in, std::string* why) {
  if (!std::isfinite(in.stamp_s())) {  // the console's system clock: any finite value
    if (why != nullptr) {
      *why = "stamp_s is not a finite number";
    }
    return false;
  }
  // Figures the agent computes with: finite, not negative except the -1 of "unknown", and
  // below 1e7 (ms: about 3 hours).
  const double figures[] = {in.window_s(), in.delay_p50_ms(), in.jitter_ms(), in.rtt_ms()};
  const char* names[] = {"window_s", "delay_p50_ms", "jitter_ms", "rtt_ms"};
  for (std::size_t i = 0; i < std::size(figures); ++i) {
    if (!std::isfinite(figures[i]) || figures[i] < -1.0 || figures[i] > 1e7) {
      if (why != nullptr) {
        *why = std::string(names[i]) + " is not a plausible figure";
      }
      return false;
    }
  }
  if (in.window_s() > 60.0 || in.last_frame_id() < in.first_frame_id()) {
    if (why != nullptr) {
      *why = in.window_s() > 60.0 ? "window_s over 60 s" : "last_frame_id before first_frame_id";
    }
    return false;
  }
  return true;
}

}  // namespace clickgo::transport::detail
