#pragma once
/// @file dds_bridge.hpp
/// @brief The DDS side of the console. A QObject meant to live in its own QThread: it owns
/// the transport nodes, decodes JPEG frames in its thread and reaches the GUI only through
/// signals (queued across threads). Transport callbacks only store data and post.

#include <QObject>
#include <QString>
#include <QTimer>
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "clickgo/console/clock_sync.hpp"
#include "clickgo/console/shown_frame.hpp"
#include "clickgo/transport/messages.hpp"

namespace clickgo::transport {
class Node;
template <class M>
class Writer;
template <class M>
class Reader;
}  // namespace clickgo::transport

namespace clickgo::console {

struct BridgeOptions {
  int domain_id = 0;
  std::string security_dir;
  std::string robot_id;  ///< connect to this robot at start (else wait for a pick)
  bool loopback_only = false;
  double heartbeat_period_s = 0.1;  ///< 10 Hz, as the agent expects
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
  void heartbeat(bool has_sample, double rtt_s, double offset_s);
  void error(const QString& text);

 private slots:
  void decodePending();
  void sendHeartbeat();

 private:
  struct RobotLink;
  void disconnectRobot();

  BridgeOptions options_;
  ClockFn clock_;
  std::unique_ptr<QTimer> heartbeat_timer_;
  std::unique_ptr<transport::Node> discovery_node_;
  std::unique_ptr<transport::Reader<transport::RobotAnnouncement>> robots_reader_;
  std::unique_ptr<RobotLink> link_;
  std::atomic<std::uint64_t> generation_{0};

  std::mutex mutex_;  // guards the fields below (written by DDS threads)
  std::optional<transport::VideoFrame> pending_frame_;
  double pending_receive_s_ = 0.0;
  bool decode_posted_ = false;
  HeartbeatExchange hb_;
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
