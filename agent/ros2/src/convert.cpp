/// @file convert.cpp
/// @brief See convert.hpp.

#include "convert.hpp"

#include <cmath>

#include "internal.hpp"

namespace clickgo::ros2::detail {

double yawOf(double x, double y, double z, double w) {
  const double s = 2.0 * (w * z + x * y);
  const double c = w * w + x * x - y * y - z * z;
  if (s == 0.0 && c == 0.0) {
    return 0.0;
  }
  return std::atan2(s, c);
}

agent::OdometrySample fromRos(const nav_msgs::msg::dds_::Odometry_& m) {
  agent::OdometrySample o;
  o.stamp_s = seconds(m.header().stamp());
  const auto& p = m.pose().pose();
  o.pose.x_m = p.position().x();
  o.pose.y_m = p.position().y();
  const auto& q = p.orientation();
  o.pose.yaw_rad = yawOf(q.x(), q.y(), q.z(), q.w());
  o.v_mps = m.twist().twist().linear().x();
  o.w_radps = m.twist().twist().angular().z();
  return o;
}

nav_msgs::msg::dds_::Odometry_ toRos(const agent::OdometrySample& o, double stamp_s,
                                     const std::string& frame_id,
                                     const std::string& child_frame_id) {
  nav_msgs::msg::dds_::Odometry_ m;
  m.header().stamp(rosTime(stamp_s));
  m.header().frame_id(frame_id);
  m.child_frame_id(child_frame_id);
  auto& p = m.pose().pose();
  p.position().x(o.pose.x_m);
  p.position().y(o.pose.y_m);
  p.orientation().z(std::sin(o.pose.yaw_rad / 2.0));
  p.orientation().w(std::cos(o.pose.yaw_rad / 2.0));
  m.twist().twist().linear().x(o.v_mps);
  m.twist().twist().angular().z(o.w_radps);
  return m;
}

std::optional<agent::LidarScan> fromRos(const sensor_msgs::msg::dds_::LaserScan_& m,
                                        std::string* why) {
  const std::size_t n = m.ranges().size();
  if (n == 0 || n > kMaxBeams) {
    *why = "beam count: " + std::to_string(n) + " beams (1.." + std::to_string(kMaxBeams) + ")";
    return std::nullopt;
  }
  if (!std::isfinite(m.angle_increment()) || m.angle_increment() == 0.0F ||
      !std::isfinite(m.angle_min())) {
    *why = "angles: angle_min " + std::to_string(m.angle_min()) + ", angle_increment " +
           std::to_string(m.angle_increment());
    return std::nullopt;
  }
  if (std::fabs(static_cast<double>(m.angle_increment()) * static_cast<double>(n)) >
      4.0 * M_PI + 1e-3) {
    *why = "angles: the beams span more than two turns";
    return std::nullopt;
  }
  if (!std::isfinite(m.range_max()) || m.range_max() <= 0.0F) {
    *why = "range_max: " + std::to_string(m.range_max());
    return std::nullopt;
  }
  agent::LidarScan s;
  s.stamp_s = seconds(m.header().stamp());
  s.angle_min_rad = m.angle_min();
  s.angle_increment_rad = m.angle_increment();
  s.range_max_m = m.range_max();
  s.ranges_m = m.ranges();
  return s;
}

sensor_msgs::msg::dds_::LaserScan_ toRos(const agent::LidarScan& s, double stamp_s,
                                         const std::string& frame_id, double scan_time_s) {
  sensor_msgs::msg::dds_::LaserScan_ m;
  m.header().stamp(rosTime(stamp_s));
  m.header().frame_id(frame_id);
  const std::size_t n = s.ranges_m.size();
  m.angle_min(static_cast<float>(s.angle_min_rad));
  m.angle_max(static_cast<float>(s.angle_rad(n == 0 ? 0 : n - 1)));
  m.angle_increment(static_cast<float>(s.angle_increment_rad));
  m.scan_time(static_cast<float>(scan_time_s));
  m.time_increment(0.0F);  // the simulated revolution is instantaneous
  m.range_min(0.0F);
  m.range_max(static_cast<float>(s.range_max_m));
  m.ranges(s.ranges_m);
  return m;
}

}  // namespace clickgo::ros2::detail
