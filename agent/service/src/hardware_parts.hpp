#pragma once
/// @file hardware_parts.hpp
/// @brief Internal: the sources a hardware file names, opened — ROS 2 base, lidar, camera
/// and joints on one participant of the ROS 2 domain; an RPLidar on a serial port; a camera
/// through OpenCV.

#include "clickgo/core/hardware_config.hpp"
#include "clickgo/core/robot_config.hpp"
#include "clickgo/hardware/hardware_driver.hpp"
#include "clickgo/service/agent_options.hpp"

namespace clickgo::service::detail {

/// @brief Opens every source. Throws std::runtime_error naming the stream and the source
/// (a port that does not open, a camera that gives no picture, a DDS domain refused).
hardware::HardwareParts makeHardwareParts(const core::HardwareConfig& config,
                                          const core::RobotConfig& robot,
                                          const AgentOptions& options);

}  // namespace clickgo::service::detail
