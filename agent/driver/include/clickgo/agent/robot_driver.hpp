#pragma once
/// @file robot_driver.hpp
/// @brief The narrow robot interface: base, 2-D lidar, camera, camera joints.
///
/// The simulator is the first implementation; real drivers (RPLidar through MRPT, V4L2,
/// a ROS 2-compatible base) come later. Every stamp is on the driver's Clock.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "clickgo/core/types.hpp"

namespace clickgo::agent {

/// @brief Wheel odometry.
struct OdometrySample {
  double stamp_s = 0.0;
  core::Pose2D pose;  ///< odometry frame (drifts)
  double v_mps = 0.0;
  double w_radps = 0.0;
};

/// @brief One lidar revolution. Beam i points at angle_min_rad + i * angle_increment_rad in
/// the sensor frame (CCW, 0 = forward). Ranges <= 0 or NaN mean no return.
struct LidarScan {
  double stamp_s = 0.0;
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  double range_max_m = 6.0;
  std::vector<float> ranges_m;
  core::Pose2D sensor_pose;  ///< sensor in the base frame
  double sensor_z_m = 0.25;

  /// Direction of beam i in the sensor frame.
  double angle_rad(std::size_t i) const {
    return angle_min_rad + static_cast<double>(i) * angle_increment_rad;
  }
  /// A real return: finite, positive and short of range_max_m (a finite beam angle, too).
  bool isReturn(std::size_t i) const {
    const double r = ranges_m[i];
    return std::isfinite(r) && r > 0.0 && r < range_max_m && std::isfinite(angle_rad(i));
  }
};

/// @brief The scan's real returns as points in the robot base frame (through sensor_pose).
inline std::vector<Eigen::Vector2d> scanPointsInBase(const LidarScan& scan) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(scan.ranges_m.size());
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    if (scan.isReturn(i)) {
      const double r = scan.ranges_m[i];
      const double a = scan.angle_rad(i);
      out.push_back(core::transformPoint(scan.sensor_pose, {r * std::cos(a), r * std::sin(a)}));
    }
  }
  return out;
}

/// @brief One camera frame with the joint values at capture.
struct CameraFrame {
  std::uint64_t frame_id = 0;
  double stamp_s = 0.0;
  cv::Mat bgr;  ///< 8UC3
  core::JointValues joints_deg;
};

class RobotDriver {
 public:
  virtual ~RobotDriver() = default;
  /// @brief Velocity command (base frame). The driver applies its own hardware limits.
  virtual void commandVelocity(double v_mps, double w_radps) = 0;
  /// @brief Camera joint command (degrees); the driver clamps to its limits.
  virtual void commandJoints(const core::JointValues& joints_deg) = 0;
  /// @brief Latest odometry (nullopt before the first sample).
  virtual std::optional<OdometrySample> latestOdometry() = 0;
  /// @brief The newest scan not yet taken, if any.
  virtual std::optional<LidarScan> takeScan() = 0;
  /// @brief The newest camera frame not yet taken, if any.
  virtual std::optional<CameraFrame> takeFrame() = 0;
  /// @brief Current camera joints (degrees).
  virtual core::JointValues joints() const = 0;
};

}  // namespace clickgo::agent
