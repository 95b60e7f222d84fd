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
/// chain order).
///
/// Two modes:
/// - real time (default): the simulator is stepped in real time on a thread of its own, the
///   camera is rendered and encoded on another.
/// - stepped (lockstep, for the bench): no thread; the caller advances the simulator with
///   step(), which publishes what is due in that step (the camera frame rendered and encoded
///   right there) and returns the stamps it published, so the caller can wait until its
///   ROS 2 readers have them. A command (cmd_vel, joints) is applied to the simulator the
///   moment it arrives: a deterministic caller waits for it (waitForVelocityCommands) before
///   the next step().
///
/// Header stamps are stamp_origin_s + simulated time (stamp_origin_s defaults to the system
/// clock at start, so the stamps are on the system clock as a real robot's are).
/// The simulator serializes every call on its own mutex, so the DDS threads commanding it
/// while the physics thread (or the stepping caller) steps it is safe.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "clickgo/core/robot_config.hpp"
#include "clickgo/core/types.hpp"
#include "clickgo/ros2/participant.hpp"
#include "clickgo/sim/simulator.hpp"
#include "clickgo/sim/world.hpp"

namespace clickgo::ros2 {

struct Ros2SimRobotOptions {
  std::string robot_file;                  ///< robot file (core::loadRobotConfig)
  std::optional<core::RobotConfig> robot;  ///< used instead of robot_file when set
  std::string world_file;                  ///< world file (sim::loadWorld)
  std::optional<sim::World> world;         ///< used instead of world_file when set
  /// Noise kind, seed, physics_dt_s and render_camera of the simulator; its lidar and camera
  /// rates are lidar_rate_hz and camera_rate_hz below. Without rendering, the camera topic
  /// carries a uniform grey JPEG of the camera's size per frame (stamps and rate as usual);
  /// the true view is then simulator().renderNow().
  sim::SimOptions sim;
  Ros2Options ros2;  ///< domain, namespace, loopback
  double odom_rate_hz = 50.0;
  double joint_states_rate_hz = 20.0;
  double camera_rate_hz = 30.0;
  double lidar_rate_hz = 10.0;
  int jpeg_quality = 80;  ///< 1..100
  /// Stepped mode: no thread, the caller drives step().
  bool stepped = false;
  /// Header stamp = stamp_origin_s + simulated time. Unset: the system clock at start.
  /// The bench passes 0 (stamps are simulated seconds).
  std::optional<double> stamp_origin_s;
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

/// @brief What one step() published. The stamps are the header stamps as a ROS 2 reader
/// decodes them (Ros2Base, Ros2Lidar and Ros2Camera report exactly these values).
struct Ros2StepOutput {
  double time_s = 0.0;  ///< simulated time after the step
  std::optional<double> odometry_stamp_s;
  std::optional<double> scan_stamp_s;
  std::optional<double> frame_stamp_s;
  std::optional<std::uint64_t> frame_id;  ///< the simulator's id of the frame published
  bool joint_states = false;              ///< a joint_states message was published
};

/// @brief One cmd_vel message as the robot received it.
struct Ros2CommandReceipt {
  std::uint64_t index = 0;         ///< 0 for the first cmd_vel received, then 1, 2, ...
  double received_steady_s = 0.0;  ///< std::chrono::steady_clock, seconds since its epoch
  double v_mps = 0.0;              ///< as received (before the simulator's limits)
  double w_radps = 0.0;
};

class Ros2SimRobot {
 public:
  /// How many Ros2CommandReceipt the robot keeps (the most recent ones).
  static constexpr std::size_t kCommandHistory = 4096;

  /// @brief Loads the files (throws core::ConfigError), checks the options and creates the
  /// simulator (throws Ros2Error), creates the participant (throws Ros2Error) and starts
  /// serving (real time) or waits for step() (stepped). The destructor stops the threads and
  /// deletes the participant.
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
  bool stepped() const;
  /// @brief The header stamp of simulated time 0.
  double stampOrigin_s() const;

  /// @brief Stepped mode only (throws Ros2Error otherwise): advances the simulator by dt_s
  /// and publishes what is due: odometry (at most one per step, at odom_rate_hz of simulated
  /// time), the scan and the camera frame the simulator produced in this step (the newest
  /// one of each when dt_s spans several), joint_states at joint_states_rate_hz. dt_s = 0
  /// publishes what is due now (the first odometry at time 0); a negative or non-finite
  /// dt_s publishes nothing. Calls are serialized (one thread is meant to step).
  Ros2StepOutput step(double dt_s);

  /// @brief The simulator, for ground truth (truePose, truePixelOf, collided, pathLength_m,
  /// time_s, noise, renderNow). Do not step() it directly (use step()); commanding it
  /// directly bypasses the ROS 2 wire.
  sim::Simulator& simulator();
  const sim::Simulator& simulator() const;

  /// @brief The cmd_vel messages received with index >= first_index that are still kept
  /// (the last kCommandHistory), in order of arrival.
  std::vector<Ros2CommandReceipt> velocityCommandsSince(std::uint64_t first_index) const;
  /// @brief Blocks until `count` cmd_vel messages in all have been received and applied to
  /// the simulator, or timeout_s passes. @return whether they have.
  bool waitForVelocityCommands(std::uint64_t count, double timeout_s) const;
  /// @brief The same for position_controller/commands (accepted ones).
  bool waitForJointCommands(std::uint64_t count, double timeout_s) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clickgo::ros2
