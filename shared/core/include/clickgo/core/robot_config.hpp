#pragma once
/// @file robot_config.hpp
/// @brief The robot file and camera_info file (docs/CONTRACT.md §Robot file, §Camera
/// calibration file), read into typed structs.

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
///
/// Required: image_width, image_height (integers > 0), camera_name, camera_matrix
/// {rows: 3, cols: 3, data} = [fx 0 cx; 0 fy cy; 0 0 1] with fx, fy > 0,
/// distortion_model: plumb_bob, distortion_coefficients 1x5 (5x1 accepted) k1 k2 p1 p2 k3.
/// Optional: rectification_matrix (3x3) and projection_matrix (3x4), size-checked, unused.
/// Any other key (at the top or in a matrix) is refused with the key named.
CameraIntrinsics loadCameraInfo(const std::string& path);
/// @brief Reads a robot file (and its calibration). Throws ConfigError naming file and key.
///
/// A file with a missing key is refused (docs/CONTRACT.md §Configuration errors), so every
/// key of the robot file's shape is required: robot.{name, footprint_m, max_speed_mps,
/// max_turn_rate_dps, max_accel_mps2}, camera.{calibration, chain, optical_axes, joints_deg,
/// joint_limits_deg}, every chain row's theta_deg, d_m, a_m, alpha_deg (`joint` is optional:
/// a row without it is fixed),
/// joints_deg and joint_limits_deg entries for every chain joint (and no other name),
/// projection.max_range_m, lidar.{pose.{x_m, y_m, z_m, yaw_deg}, range_max_m, beams}.
/// A key outside this shape is refused (a misspelt limit must not be ignored), and so is a key
/// given twice in one map (in every ClickGo YAML file). Checks: numbers finite;
/// speeds, max_range_m, range_max_m > 0; beams > 0; footprint >= 3 vertices, simple, with
/// area (a clockwise one is stored counter-clockwise); limits min <= max and defaults within
/// them; joint names unique; optical axes signed and right-handed; the calibration file
/// (relative to the robot file) exists and passes loadCameraInfo.
RobotConfig loadRobotConfig(const std::string& path);

}  // namespace clickgo::core
