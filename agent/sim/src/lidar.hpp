#pragma once
/// @file lidar.hpp
/// @brief Internal: one lidar revolution ray-cast against a scene.

#include <random>

#include "clickgo/agent/robot_driver.hpp"
#include "clickgo/core/robot_config.hpp"
#include "scene.hpp"

namespace clickgo::sim::detail {

/// @brief Casts config.beams beams (angle_min -pi, increment 2 pi / beams) from the lidar
/// mounted at config's pose on a robot at `robot_pose` (world). Each range gets Gaussian
/// noise of sigma_m; beams with no return within range_max_m are NaN.
agent::LidarScan castScan(const Scene& scene, const core::Pose2D& robot_pose,
                          const core::LidarConfig& config, double sigma_m, std::mt19937_64& rng,
                          double stamp_s);

}  // namespace clickgo::sim::detail
