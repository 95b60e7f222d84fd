#pragma once
/// @file dds_bridge.hpp
/// @brief The DDS side of the console. A QObject meant to live in its own QThread: it owns
/// the transport nodes, decodes JPEG frames in its thread and reaches the GUI only through
/// signals (queued across threads). Transport callbacks only store data and post.
///
/// It believes only the robot: of the connected robot's partition it passes on the video,
/// description, odometry, scan, navigation status, path and heartbeats written by the
/// participant that announces that robot on clickgo/robots (RobotAnnouncers), and ignores,
/// counts and reports (ignoredSamples, at most once per ignored_report_period_s per topic)
/// what any other participant writes there. It carries data only: who is in control is the
/// view-model's business.

#include <QObject>
#include <QString>
#include <QTimer>
#include <array>
#include <atomic>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "clickgo/console/robot_trust.hpp"
#include "clickgo/console/shown_frame.hpp"
#include "clickgo/console/video_pipeline.hpp"
#include "clickgo/transport/heartbeat.hpp"
#include "clickgo/transport/link_profile.hpp"
#include "clickgo/transport/messages.hpp"

namespace clickgo::transport {
class Node;
template <class M>
class Writer;
template <class M>
class Reader;
enum class TopicId;
}  // namespace clickgo::transport

namespace clickgo::console {

struct BridgeOptions {
  int domain_id = 0;
  std::string security_dir;  ///< non-empty: DDS Security on (announcers need the robot's CN)
  std::string robot_id;      ///< connect to this robot at start (else wait for a pick)
  /// The console's name for people: the sender_id of its heartbeats, which the agent shows
  /// as the name of the console in control.
  std::string console_name = "console";
  bool loopback_only = false;
  transport::LinkProfile link;      ///< --link FILE (default: the LAN link)
  double heartbeat_period_s = 0.1;  ///< 10 Hz, as the agent expects
  /// Ignored samples of a topic are reported at most this often.
  double ignored_report_period_s = 3.0;
  /// On a TCP link that only connects out (a console behind NAT): after this long without a
  /// heartbeat of the robot, once it was heard, the robot's node is made again. Fast DDS
  /// 2.9.1 redials a reset connection but its listening peer keeps writing on the dead one,
  /// so the old node would stay deaf (docs/LINK.md). At most once per relink_period_s.
  double relink_after_s = 3.0;
  double relink_period_s = 5.0;
};

class DdsBridge : public QObject {
  Q_OBJECT

 public:
  using ClockFn = std::function<double()>;
  explicit DdsBridge(BridgeOptions options, ClockFn clock = {}, QObject* parent = nullptr);
  ~DdsBridge() override;

  /// @brief Creates a thread, moves a bridge there and starts it; stopping the returned
  /// handle (destructor) shuts the bridge down in its thread and joins.
  class Threaded;

  /// @brief The GUID prefix of the participant of the robot node (what the agent names in
  /// NavStatus::controller_participant when this console is in control); empty when not
  /// connected. Thread-safe.
  std::string robotParticipantId() const;
  /// @brief Samples of the connected robot's partition ignored since connecting because
  /// another participant than the robot's wrote them (own heartbeats not counted).
  /// Thread-safe.
  std::uint64_t ignoredCount(transport::TopicId topic) const;

 public slots:
  /// @brief Creates the discovery node (and the robot node if a robot id was given).
  void start();
  /// @brief (Re)connects to one robot's partition.
  void connectRobot(const QString& robot_id);
  void sendGoal(const clickgo::transport::CmdGoal& goal);
  void sendVelocity(const clickgo::transport::CmdVelocity& cmd);
  void sendControl(const clickgo::transport::CmdControl& cmd);
  /// @brief Sends a zero velocity command, then deletes every DDS entity.
  void shutdown();

 signals:
  void robotAnnounced(const clickgo::transport::RobotAnnouncement& a);
  void robotGone(const QString& robot_id);
  void connected(const QString& robot_id);
  void robotDescription(const clickgo::transport::RobotDescription& d);
  void frame(const clickgo::console::ShownFrame& f);
  void odometry(const clickgo::transport::Odometry& o);
  void scan(const clickgo::transport::Scan& s);
  void navStatus(const clickgo::transport::NavStatus& s);
  void path(const clickgo::transport::Path& p);
  /// @brief A heartbeat of the robot that answers ours (sample set when it is a new echo).
  void heartbeat(bool has_sample, double rtt_s, double offset_s);
  /// @brief The robot node exists: its participant's GUID prefix (after connected()).
  void ownParticipant(const QString& robot_id, const QString& participant_id);
  /// @brief Samples of `topic` ("video", "nav_status", ... as transport::topicName without
  /// "clickgo/") from another participant than robot_id's were ignored: `total` since
  /// connecting. Not for heartbeats (other consoles send them, rightly).
  void ignoredSamples(const QString& topic, const QString& robot_id, quint64 total);
  void error(const QString& text);

 private slots:
  void decodePending();
  void sendHeartbeat();

 private:
  struct RobotLink;
  void disconnectRobot();
  /// On a TCP client link, makes the robot's node again when the robot went silent.
  void relinkIfDeaf();
  /// @brief Whether a sample of `topic` in robot_id's partition comes from robot_id's
  /// announcer; counts (and reports) the ones that do not. Before robot_id is announced
  /// nothing is believed; a description (sent once) is then kept by sender in case its
  /// announcement comes next. Called on DDS threads.
  bool fromRobot(transport::TopicId topic, const std::string& robot_id,
                 const transport::Sender& sender,
                 const transport::RobotDescription* pending = nullptr);
  void onAnnouncement(const transport::RobotAnnouncement& a, const transport::Sender& sender);

  BridgeOptions options_;
  ClockFn clock_;
  std::unique_ptr<QTimer> heartbeat_timer_;
  std::unique_ptr<transport::Node> discovery_node_;
  std::unique_ptr<transport::Reader<transport::RobotAnnouncement>> robots_reader_;
  std::unique_ptr<RobotLink> link_;
  std::atomic<std::uint64_t> generation_{0};

  std::string participant_name_;  ///< of the DDS participants (unique per process)

  VideoPipeline video_;                ///< thread-safe where it says so
  double last_decode_error_s_ = -1e9;  ///< bridge thread
  double last_relink_s_ = -1e9;        ///< bridge thread
  mutable std::mutex mutex_;           // guards the fields below (written by DDS threads)
  transport::HeartbeatExchange hb_;
  /// (seq, send stamp) of our recent heartbeats: the robot answers every console, and only
  /// its answers to ours go into hb_.
  RobotAnnouncers announcers_;
  std::string own_participant_;  ///< of the robot node
  std::string link_robot_id_;    ///< the connected robot
  double robot_heard_s_ = -1.0;  ///< its last heartbeat (clock_); kept across a relink
  /// Descriptions heard in the robot's partition before its announcement, by participant.
  std::map<std::string, transport::RobotDescription> pending_descriptions_;
  static constexpr std::size_t kPendingKept = 8;
  static constexpr std::size_t kTopics = 12;
  std::array<std::uint64_t, kTopics> ignored_{};
  std::array<double, kTopics> ignored_reported_s_{};
};

/// @brief Owns a QThread running a DdsBridge; destruction shuts down and joins.
class DdsBridge::Threaded {
 public:
  Threaded(BridgeOptions options, ClockFn clock = {});
  ~Threaded();
  Threaded(const Threaded&) = delete;
  Threaded& operator=(const Threaded&) = delete;
  DdsBridge* bridge() const { return bridge_; }
  /// @brief Starts the thread and the bridge in it.
  void start();
  /// @brief Shuts the bridge down (blocking) and joins the thread; idempotent.
  void stop();

 private:
  std::unique_ptr<class QThread> thread_;
  DdsBridge* bridge_ = nullptr;
};

}  // namespace clickgo::console
