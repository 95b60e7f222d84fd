#pragma once
/// @file node.hpp
/// @brief A small typed publish/subscribe façade over Fast DDS. No Fast DDS header here.
///
/// One Node is one DomainParticipant. Per-robot topics live in partition "robot.<robot_id>";
/// clickgo/robots lives in the default partition. The QoS of every topic is fixed in one
/// place (qos.cpp) after docs/CONTRACT.md §DDS topics and QoS. Callbacks run on Fast DDS
/// threads: keep them short.
///
/// Things worth knowing:
/// - Every sample comes with its Sender: the participant that wrote it, from the RTPS
///   header (and, with DDS Security, its certificate subject). Tell peers apart by it, never
///   by a field of the message.
/// - A reader also matches the writers of its own Node on the same topic (heartbeat goes
///   both ways): filter your own samples with participantId(); on_matched counts them too.
/// - Incoming values are delivered as they are (NaN included); only sizes and the contract's
///   words are checked: a sample over the bounds of idl/*.idl (JPEG 4 MB, 10000 beams and
///   path poses, 16 joints, strings 32-512 bytes) or with an unknown state word is dropped,
///   logged and reported to on_rejected; write() refuses to send one.
/// - Readers hold a bounded number of samples (DDS resource limits): a flood costs at most
///   that much memory; what a reader cannot hold is lost like any best-effort sample.
/// - Writers and readers may outlive their Node; write() then returns false.
/// - Fast DDS exits the process on a domain id above 232: the constructor refuses them.

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "clickgo/transport/link_profile.hpp"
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
  /// false: UDP only, no shared memory (measures the network path; talks to Fast DDS 3
  /// peers on the same host, whose SHM is incompatible).
  bool shared_memory = true;
  /// Transport and discovery (link_profile.hpp). The default is the LAN link above (UDP +
  /// shared memory, multicast discovery); tcp replaces UDP and shared memory with TCP only
  /// (loopback_only then means TCP on 127.0.0.1 only; shared_memory is not used).
  LinkProfile link;
};

/// Which topic a message type goes on (name and QoS), by message type.
enum class TopicId {
  robots, video, robot_description, odometry, scan, nav_status, path,
  cmd_velocity, cmd_goal, cmd_control, heartbeat, link_report,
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
template <> struct TopicOf<LinkReport> { static constexpr TopicId id = TopicId::link_report; };

/// Reader events. Any may be empty. Exceptions thrown by a callback are caught and logged.
template <class M>
struct ReaderCallbacks {
  std::function<void(const M&)> on_data;
  /// As on_data, with the writer's identity; both are called when both are set.
  std::function<void(const M&, const Sender&)> on_sample;
  /// A sample that arrived but was dropped (over a bound, unknown word): who sent it, why.
  std::function<void(const Sender&, const std::string& why)> on_rejected;
  /// A writer of this topic went away: unmatched (deleted, participant gone) or lost
  /// liveliness (topics with a lease). Says which participant's writer it was.
  std::function<void(const Sender&)> on_writer_gone;
  /// For the robots topic: an announced robot went away, once per announcement: its agent
  /// stopped (writer deleted, participant gone) or lost liveliness (killed: ~1 s lease).
  std::function<void(const std::string& robot_id)> on_instance_gone;
  /// cmd_velocity: no sample within 0.2 s; fires again every 0.2 s while none arrives
  /// (starts after the first sample).
  std::function<void()> on_deadline_missed;
  /// Topics with liveliness (cmd_velocity 0.5 s lease, robots 1 s): false when a live
  /// writer was lost (killed, frozen process, or deleted), true when one became alive.
  std::function<void(bool alive)> on_liveliness;
  std::function<void(int matched_writers)> on_matched;  ///< current number of writers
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

  /// Throws TransportError for a per-robot topic when options().robot_id is empty, or when
  /// Fast DDS refuses (e.g. DDS Security permissions deny the topic).
  template <class M>
  std::unique_ptr<Writer<M>> createWriter();
  /// As createWriter(). The callbacks are called from Fast DDS threads.
  template <class M>
  std::unique_ptr<Reader<M>> createReader(ReaderCallbacks<M> callbacks);

  const NodeOptions& options() const;
  /// @brief This participant's GUID prefix (Sender::participant of what it writes).
  std::string participantId() const;

 private:
  std::unique_ptr<detail::NodeImpl> impl_;
};

}  // namespace clickgo::transport
