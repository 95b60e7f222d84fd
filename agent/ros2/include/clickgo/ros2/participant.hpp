#pragma once
/// @file participant.hpp
/// @brief A DDS participant on a ROS 2 domain, talking to ROS 2 nodes with ROS 2's wire
/// conventions (no ROS installation). No Fast DDS header here.
///
/// - Topics: "rt/<namespace>/<name>"; a name starting with '/' ignores the namespace.
/// - Types: "<pkg>::msg::dds_::<Type>_", CDR laid out after the .msg files.
/// - QoS: commands (cmd_vel, joint commands) are written with ROS 2's default profile
///   (reliable, volatile, keep last 10); sensor streams are read best effort (matches both a
///   best-effort and a reliable ROS 2 writer), volatile, keep last 5. Default partition.
/// - One Ros2Participant is one DomainParticipant, separate from ClickGo's own. The drivers
///   made on it may outlive it (they then stop receiving and sending).

#include <memory>
#include <stdexcept>
#include <string>

namespace clickgo::ros2 {

class Ros2Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Ros2Options {
  int domain_id = 0;               ///< ROS_DOMAIN_ID, 0..232; others throw Ros2Error
  std::string namespace_;          ///< node namespace ("" or "robot1" or "/robot1")
  bool loopback_only = false;      ///< UDP on 127.0.0.1 only plus shared memory (tests)
  double lease_duration_s = 10.0;  ///< participant lease, (0, 3600] s
  /// false: UDP only (a ROS 2 peer on Fast DDS 3 on the same host cannot use 2.x SHM).
  bool shared_memory = true;
  std::string participant_name = "clickgo_ros2";
};

/// @brief The DDS topic of a ROS 2 topic name: "rt/" + namespace + "/" + name, with empty
/// segments and repeated or trailing slashes removed; an absolute name ("/odom") ignores
/// the namespace. ros2TopicName("", "cmd_vel") == "rt/cmd_vel",
/// ros2TopicName("/robot1", "cmd_vel") == "rt/robot1/cmd_vel".
std::string ros2TopicName(const std::string& ns, const std::string& name);

namespace detail {
struct ParticipantCore;
}

class Ros2Participant {
 public:
  explicit Ros2Participant(const Ros2Options& options);  ///< throws Ros2Error
  ~Ros2Participant();  ///< deletes every contained entity, then the participant
  Ros2Participant(const Ros2Participant&) = delete;
  Ros2Participant& operator=(const Ros2Participant&) = delete;

  const Ros2Options& options() const;
  /// @brief ros2TopicName(options().namespace_, name).
  std::string topicName(const std::string& name) const;

  /// Internal: what the drivers share with the participant.
  const std::shared_ptr<detail::ParticipantCore>& core() const { return core_; }

 private:
  std::shared_ptr<detail::ParticipantCore> core_;
};

}  // namespace clickgo::ros2
