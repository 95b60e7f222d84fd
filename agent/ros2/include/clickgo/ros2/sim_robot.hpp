#pragma once
/// @file sim_robot.hpp
/// @brief The built-in simulator served as a ROS 2 robot (clickgo-ros2-robot, the ROS 2
/// tests and the bench). No Fast DDS header here.
///
/// Publishes, in the participant's namespace: odom (nav_msgs/Odometry, best effort, 50 Hz),
/// scan (sensor_msgs/LaserScan, best effort, at the simulator's lidar rate), camera
/// (sensor_msgs/CompressedImage JPEG on image_raw/compressed, best effort, 30 fps) and
/// joint_states (sensor_msgs/JointState, best effort, 20 Hz, radians); subscribes cmd_vel
/// (geometry_msgs/Twist, reliable, as a ROS 2 base controller does) and
/// position_controller/commands (std_msgs/Float64MultiArray, radians, in the robot file's
/// chain order). The simulator is stepped in real time on a thread of its own, the camera
/// is rendered and encoded on another. Header stamps are on the system clock
/// (start time + simulated time).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "clickgo/core/robot_config.hpp"
#include "clickgo/core/types.hpp"
#include "clickgo/ros2/participant.hpp"

namespace clickgo::ros2 {

struct Ros2SimRobotOptions {
  std::string robot_file;  ///< robot file (core::loadRobotConfig)
  std::string world_file;  ///< world file (sim::loadWorld)
  Ros2Options ros2;        ///< domain, namespace, loopback
  double odom_rate_hz = 50.0;
  double joint_states_rate_hz = 20.0;
  double camera_rate_hz = 30.0;
  double lidar_rate_hz = 10.0;
  int jpeg_quality = 80;
};

/// @brief What the simulated robot has published and received so far.
struct Ros2SimRobotCounts {
  std::uint64_t odometry = 0;
  std::uint64_t scans = 0;
  std::uint64_t frames = 0;
  std::uint64_t joint_states = 0;
  std::uint64_t velocity_commands = 0;
  std::uint64_t joint_commands = 0;
};

class Ros2SimRobot {
 public:
  /// @brief Loads the files (throws core::ConfigError), creates the participant (throws
  /// Ros2Error) and starts serving. The destructor stops the threads and deletes the
  /// participant.
  explicit Ros2SimRobot(const Ros2SimRobotOptions& options);
  ~Ros2SimRobot();
  Ros2SimRobot(const Ros2SimRobot&) = delete;
  Ros2SimRobot& operator=(const Ros2SimRobot&) = delete;

  const core::RobotConfig& robot() const;
  /// @brief The joints of the position controller (the chain's joints, in chain order).
  const std::vector<std::string>& jointOrder() const;
  /// @brief Ground truth: the simulated robot's pose in the world.
  core::Pose2D truePose() const;
  Ros2SimRobotCounts counts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clickgo::ros2
