#pragma once
/// @file drivers.hpp
/// @brief The robot streams (agent/streams.hpp) from ROS 2 topics. No Fast DDS header here.
///
/// Topic names are resolved with the participant's namespace (see ros2TopicName). DDS
/// callbacks only store the newest sample; conversion and checks happen there, image
/// decoding in takeFrame(). Every method is thread-safe. Stamps are the ROS header stamps
/// (system clock, seconds); StreamStats::last_local_s is the local arrival time.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "clickgo/agent/streams.hpp"
#include "clickgo/ros2/participant.hpp"

namespace clickgo::ros2 {

namespace detail {
class Endpoint;
struct StreamState;
}  // namespace detail

/// @brief geometry_msgs/Twist out on cmd_vel (reliable, keep last 10),
/// nav_msgs/Odometry in (best effort): x, y, yaw (from the quaternion), v = twist.linear.x,
/// w = twist.angular.z, stamp = header stamp.
class Ros2Base final : public agent::BaseDriver {
 public:
  Ros2Base(Ros2Participant& participant, const std::string& cmd_vel_topic = "cmd_vel",
           const std::string& odom_topic = "odom");
  ~Ros2Base() override;

  /// A non-finite value is sent as a stop (0, 0).
  void commandVelocity(double v_mps, double w_radps) override;
  std::optional<agent::OdometrySample> latestOdometry() override;
  agent::StreamStats odometryStats() const override;
  /// @brief ROS 2 readers matched by the cmd_vel writer.
  int matchedCommandReaders() const;

 private:
  std::shared_ptr<detail::StreamState> state_;
  std::unique_ptr<detail::Endpoint> cmd_;
  std::unique_ptr<detail::Endpoint> odom_;
};

/// @brief sensor_msgs/LaserScan in (best effort) → agent::LidarScan with the given mounting
/// pose (the robot file's lidar.pose; no tf). Scans with no beams or more than 16384, or a
/// non-finite or zero angle_increment, non-finite angle_min or range_max are refused:
/// dropped, counted (refused()) and warned about once.
class Ros2Lidar final : public agent::LidarSource {
 public:
  Ros2Lidar(Ros2Participant& participant, const core::Pose2D& sensor_pose, double sensor_z_m = 0.25,
            const std::string& topic = "scan");
  ~Ros2Lidar() override;

  std::optional<agent::LidarScan> takeScan() override;
  agent::StreamStats stats() const override;
  std::uint64_t refused() const;

 private:
  std::shared_ptr<detail::StreamState> state_;
  std::unique_ptr<detail::Endpoint> scan_;
};

/// @brief How Ros2Camera reads its topic.
enum class CameraFormat {
  automatic,   ///< compressed when the topic name ends in "/compressed", else raw
  compressed,  ///< sensor_msgs/CompressedImage (JPEG or PNG)
  raw,         ///< sensor_msgs/Image: rgb8, bgr8 or mono8 (others refused)
};
/// Parses "auto" / "compressed" / "raw"; throws Ros2Error otherwise.
CameraFormat parseCameraFormat(const std::string& word);

/// @brief Camera frames (best effort) → agent::CameraFrame (BGR 8UC3; mono8 expanded).
/// The DDS callback keeps only the newest undecoded sample; a decoder thread of the camera
/// decodes it (a 640x480 JPEG is 2-3 ms: not the control cycle's time, nor the DDS
/// listener's) and keeps the newest decoded frame for takeFrame(). Frame ids count up from
/// 1 per decoded frame; stamp = header stamp. Undecodable images and unsupported encodings
/// are refused (counted, warned about once per reason).
class Ros2Camera final : public agent::CameraSource {
 public:
  Ros2Camera(Ros2Participant& participant, const std::string& topic = "image_raw/compressed",
             CameraFormat format = CameraFormat::automatic);
  ~Ros2Camera() override;

  /// The newest decoded frame not taken yet (never blocks).
  std::optional<agent::CameraFrame> takeFrame() override;
  agent::StreamStats stats() const override;
  std::uint64_t refused() const;
  /// @brief Frames decoded so far (stats().samples counts the samples that arrived).
  std::uint64_t decodedFrames() const;
  /// @brief compressed or raw, as resolved at construction.
  CameraFormat format() const;

 private:
  void decodeLoop();
  void decode(std::vector<std::uint8_t>& data, const std::string& encoding, std::uint32_t width,
              std::uint32_t height, std::uint32_t step, double stamp_s);

  std::shared_ptr<detail::StreamState> state_;
  CameraFormat format_;
  std::unique_ptr<detail::Endpoint> image_;
  std::thread decoder_;  ///< joined in the destructor, before image_ goes
};

/// @brief sensor_msgs/JointState in (best effort; radians → degrees, by name) and
/// std_msgs/Float64MultiArray out (reliable; radians in joint_order) to a position
/// controller's commands topic, as ros2_control's forward_command_controller takes them.
class Ros2Joints final : public agent::JointsDriver {
 public:
  /// @param joint_order the controller's joints, in its order; commandJoints() sends one
  ///        value per name (a joint missing from the command keeps its last known value).
  Ros2Joints(Ros2Participant& participant, std::vector<std::string> joint_order,
             const std::string& states_topic = "joint_states",
             const std::string& commands_topic = "position_controller/commands");
  ~Ros2Joints() override;

  /// Unknown names are ignored; non-finite values keep the joint where it is.
  void commandJoints(const core::JointValues& joints_deg) override;
  /// Latest joint_states (degrees), every joint the robot reports (names over 64 joints or
  /// with a non-finite position are left out). Empty before the first sample.
  core::JointValues joints() const override;
  agent::StreamStats stats() const;
  int matchedCommandReaders() const;

 private:
  std::vector<std::string> order_;
  std::shared_ptr<detail::StreamState> state_;
  std::unique_ptr<detail::Endpoint> states_;
  std::unique_ptr<detail::Endpoint> commands_;
};

}  // namespace clickgo::ros2
