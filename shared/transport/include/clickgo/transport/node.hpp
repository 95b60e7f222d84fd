#pragma once
/// @file node.hpp
/// @brief A small typed publish/subscribe façade over Fast DDS. No Fast DDS header here.
///
/// One Node is one DomainParticipant. Per-robot topics live in partition "robot.<robot_id>";
/// clickgo/robots lives in the default partition. The QoS of every topic is fixed in one
/// place (qos.cpp) after SPEC §5. Callbacks run on Fast DDS threads: keep them short.

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "clickgo/transport/messages.hpp"

namespace clickgo::transport {

class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct NodeOptions {
  int domain_id = 0;             ///< 0..232; others throw TransportError
  std::string robot_id;          ///< partition of per-robot topics; may be empty for discovery
  std::string participant_name = "clickgo";
  std::string security_dir;      ///< DDS Security files (see docs/SECURITY.md); empty = off
  bool loopback_only = false;    ///< UDP on 127.0.0.1 only plus SHM (tests)
  double lease_duration_s = 2.0; ///< participant lease (link-loss detection of a dead peer)
};

/// Which topic a message type goes on (name and QoS), by message type.
enum class TopicId {
  robots, video, robot_description, odometry, scan, nav_status, path,
  cmd_velocity, cmd_goal, cmd_control, heartbeat,
};
/// "clickgo/robots", ...
const char* topicName(TopicId id);

template <class M> struct TopicOf;
template <> struct TopicOf<RobotAnnouncement> { static constexpr TopicId id = TopicId::robots; };
template <> struct TopicOf<VideoFrame> { static constexpr TopicId id = TopicId::video; };
template <> struct TopicOf<RobotDescription> { static constexpr TopicId id = TopicId::robot_description; };
template <> struct TopicOf<Odometry> { static constexpr TopicId id = TopicId::odometry; };
template <> struct TopicOf<Scan> { static constexpr TopicId id = TopicId::scan; };
template <> struct TopicOf<NavStatus> { static constexpr TopicId id = TopicId::nav_status; };
template <> struct TopicOf<Path> { static constexpr TopicId id = TopicId::path; };
template <> struct TopicOf<CmdVelocity> { static constexpr TopicId id = TopicId::cmd_velocity; };
template <> struct TopicOf<CmdGoal> { static constexpr TopicId id = TopicId::cmd_goal; };
template <> struct TopicOf<CmdControl> { static constexpr TopicId id = TopicId::cmd_control; };
template <> struct TopicOf<Heartbeat> { static constexpr TopicId id = TopicId::heartbeat; };

/// Reader events. Any may be empty.
template <class M>
struct ReaderCallbacks {
  std::function<void(const M&)> on_data;
  /// For the robots topic: an announcing writer went away (its robot id, if known).
  std::function<void(const std::string& robot_id)> on_instance_gone;
  std::function<void()> on_deadline_missed;     ///< cmd_velocity: no sample within 0.2 s
  std::function<void(bool alive)> on_liveliness; ///< writer liveliness changed
  std::function<void(int matched_writers)> on_matched;
};

namespace detail {
class WriterImpl;
class ReaderImpl;
class NodeImpl;
}  // namespace detail

template <class M>
class Writer {
 public:
  explicit Writer(std::unique_ptr<detail::WriterImpl> impl);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  /// @return false if the sample could not be written (never throws)
  bool write(const M& message);
  int matchedReaders() const;

 private:
  std::unique_ptr<detail::WriterImpl> impl_;
};

template <class M>
class Reader {
 public:
  explicit Reader(std::unique_ptr<detail::ReaderImpl> impl);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  int matchedWriters() const;

 private:
  std::unique_ptr<detail::ReaderImpl> impl_;
};

class Node {
 public:
  explicit Node(const NodeOptions& options);  ///< throws TransportError
  ~Node();                                    ///< deletes every entity, then the participant
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  template <class M>
  std::unique_ptr<Writer<M>> createWriter();
  template <class M>
  std::unique_ptr<Reader<M>> createReader(ReaderCallbacks<M> callbacks);

  const NodeOptions& options() const;

 private:
  std::unique_ptr<detail::NodeImpl> impl_;
};

}  // namespace clickgo::transport
