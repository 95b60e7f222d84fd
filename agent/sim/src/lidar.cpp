/// @file lidar.cpp
/// @brief The simulated 2-D lidar (RPLidar-like, one instantaneous revolution).

#include "lidar.hpp"

#include <cmath>
#include <limits>

namespace clickgo::sim::detail {

agent::LidarScan castScan(const Scene& scene, const core::Pose2D& robot_pose,
                          const core::LidarConfig& config, double sigma_m, std::mt19937_64& rng,
                          double stamp_s) {
  agent::LidarScan scan;
  const int beams = std::max(1, config.beams);
  scan.stamp_s = stamp_s;
  scan.angle_min_rad = -core::kPi;
  scan.angle_increment_rad = 2.0 * core::kPi / beams;
  scan.range_max_m = config.range_max_m;
  scan.sensor_pose = {config.x_m, config.y_m, core::degToRad(config.yaw_deg)};
  scan.sensor_z_m = config.z_m;
  scan.ranges_m.resize(static_cast<std::size_t>(beams));

  const Eigen::Vector2d origin =
      core::transformPoint(robot_pose, Eigen::Vector2d(config.x_m, config.y_m));
  const double yaw0 = robot_pose.yaw_rad + scan.sensor_pose.yaw_rad;
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int i = 0; i < beams; ++i) {
    const double a = yaw0 + scan.angle_rad(static_cast<std::size_t>(i));
    double r = castRay(scene, origin, {std::cos(a), std::sin(a)}, config.z_m);
    if (sigma_m > 0.0) {
      r += sigma_m * noise(rng);  // drawn for every beam so the stream does not depend on hits
    }
    const bool valid = std::isfinite(r) && r > 0.0 && r <= config.range_max_m;
    scan.ranges_m[static_cast<std::size_t>(i)] =
        valid ? static_cast<float>(r) : std::numeric_limits<float>::quiet_NaN();
  }
  return scan;
}

}  // namespace clickgo::sim::detail
