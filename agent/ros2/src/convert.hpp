#pragma once
/// @file convert.hpp
/// @brief Internal: ROS 2 messages ↔ ClickGo samples (shared by the drivers and the
/// simulated robot). Pure functions.

#include <optional>
#include <string>

#include "clickgo/agent/robot_driver.hpp"
#include "nav_msgs.h"
#include "sensor_msgs.h"

namespace clickgo::ros2::detail {

/// Yaw of a quaternion (any scale); 0 for a zero one.
double yawOf(double x, double y, double z, double w);

agent::OdometrySample fromRos(const nav_msgs::msg::dds_::Odometry_& m);
nav_msgs::msg::dds_::Odometry_ toRos(const agent::OdometrySample& o, double stamp_s,
                                     const std::string& frame_id,
                                     const std::string& child_frame_id);

constexpr std::size_t kMaxBeams = 16384;
/// @return the scan, or nullopt with why set when it is refused.
std::optional<agent::LidarScan> fromRos(const sensor_msgs::msg::dds_::LaserScan_& m,
                                        std::string* why);
sensor_msgs::msg::dds_::LaserScan_ toRos(const agent::LidarScan& s, double stamp_s,
                                         const std::string& frame_id, double scan_time_s);

}  // namespace clickgo::ros2::detail
