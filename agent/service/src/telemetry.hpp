#pragma once
/// @file telemetry.hpp
/// @brief Internal: the driver's samples as the messages the agent publishes.

#include "clickgo/agent/robot_driver.hpp"
#include "clickgo/transport/messages.hpp"

namespace clickgo::service::detail {

/// @param stamp_s wire stamp; odom_pose the base's odometry pose at the scan
transport::Scan scanMessage(const agent::LidarScan& scan, double stamp_s, core::Pose2D odom_pose);
/// The frame's metadata (the JPEG is added by the video thread).
transport::VideoFrame frameMessage(const agent::CameraFrame& frame, double stamp_s,
                                   core::Pose2D odom_pose);

}  // namespace clickgo::service::detail
