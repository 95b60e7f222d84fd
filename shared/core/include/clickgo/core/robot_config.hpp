#pragma once
/// @file robot_config.hpp
/// @brief The robot file and camera_info file of SPEC §1, read into typed structs.

#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "clickgo/core/camera_model.hpp"
#include "clickgo/core/camera_rig.hpp"
#include "clickgo/core/kinematics.hpp"
#include "clickgo/core/types.hpp"

namespace clickgo::core {

/// @brief A configuration error: names the file and the key (e.g. "robot.max_speed_mps").
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, std::string key, const std::string& what);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  std::string key_;
};

struct LidarConfig {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.25;
  double yaw_deg = 0.0;
  double range_max_m = 6.0;
  int beams = 360;
};

struct RobotConfig {
  std::string name;
  Polygon2D footprint_m;  ///< base frame, CCW
  double max_speed_mps = 0.4;
  double max_turn_rate_dps = 90.0;
  double max_accel_mps2 = 0.5;
  std::string calibration_file;  ///< absolute path of the camera_info file
  CameraIntrinsics camera;
  std::vector<DhRow> chain;
  OpticalAxes optical_axes{"+x", "+y", "+z"};
  JointValues joints_deg;  ///< defaults
  std::map<std::string, std::pair<double, double>> joint_limits_deg;
  double max_range_m = 6.0;
  LidarConfig lidar;

  CameraRig rig() const;
  /// @brief The given joints clamped to their limits (a non-finite value becomes the
  /// default); unknown names throw std::invalid_argument.
  JointValues clampJoints(const JointValues& joints_deg) const;
};

/// @brief Reads a camera_info YAML file. Throws ConfigError naming the file and key.
CameraIntrinsics loadCameraInfo(const std::string& path);
/// @brief Reads a robot file (and its calibration). Throws ConfigError naming file and key.
RobotConfig loadRobotConfig(const std::string& path);

}  // namespace clickgo::core
