#pragma once
/// @file console_client.hpp
/// @brief A minimal console-side DDS client of the agent (no Qt): heartbeats, commands, and
/// what the agent publishes. Used by the agent tests and clickgo-agent-probe; it follows the
/// same contract a console must follow (heartbeat at 10 Hz, commands stamped with the system
/// clock, joystick commands streamed while held).

#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "clickgo/transport/heartbeat.hpp"
#include "clickgo/transport/link_profile.hpp"
#include "clickgo/transport/messages.hpp"
#include "clickgo/transport/node.hpp"

namespace clickgo::service {

struct ConsoleClientOptions {
  int domain_id = 0;
  std::string robot_id;
  std::string client_id = "test-console";
  bool loopback_only = false;
  std::string security_dir;  ///< DDS Security files of this console's identity; empty = off
  double lease_duration_s = 2.0;
  double heartbeat_period_s = 0.1;
  transport::LinkProfile link;  ///< default: the LAN; a WAN profile (link_profile.hpp)
  /// Send take_control once when the robot is first heard (as the console does).
  bool take_control = true;
};

/// @brief Statistics of the video received.
struct VideoStats {
  std::uint64_t frames = 0;
  std::uint64_t bytes = 0;
  double first_s = 0.0;  ///< steady seconds of the first and last frame
  double last_s = 0.0;
  std::vector<double> latencies_s;  ///< receive wall time - capture stamp
};

class ConsoleClient {
 public:
  explicit ConsoleClient(const ConsoleClientOptions& options);
  ~ConsoleClient();
  ConsoleClient(const ConsoleClient&) = delete;
  ConsoleClient& operator=(const ConsoleClient&) = delete;

  // ----- waiting for data (timeouts in seconds; false on timeout) -----
  bool waitForFrame(double timeout_s, transport::VideoFrame* frame, std::uint64_t after_id = 0);
  bool waitForDescription(double timeout_s, transport::RobotDescription* description);
  /// @brief Waits for a nav_status received after the call that satisfies pred.
  bool waitForStatus(const std::function<bool(const transport::NavStatus&)>& pred, double timeout_s,
                     transport::NavStatus* status = nullptr);
  std::optional<transport::NavStatus> latestStatus() const;
  /// @brief The newest clickgo/odometry sample, if any.
  std::optional<transport::Odometry> latestOdometry() const;
  /// @brief True once the announcement of robot_id was seen (and not gone since).
  bool robotAnnounced(const std::string& robot_id) const;
  /// @brief True once the announcement of robot_id went away after being seen.
  bool robotGone(const std::string& robot_id) const;
  /// @brief Round-trip time from the agent's heartbeat echoes, if any.
  std::optional<double> rtt() const;
  /// @brief This client's participant (what the agent knows it by).
  std::string participantId() const;
  /// @brief The latest nav_status names this client as the controller.
  bool inControl() const;
  VideoStats videoStats() const;
  void resetVideoStats();
  /// @brief Called with every video sample as it arrives (on a DDS thread); empty: none.
  void setFrameSink(std::function<void(const transport::VideoFrame&)> sink);

  // ----- commands (stamped now on the system clock) -----
  void sendGoal(std::uint64_t goal_id, std::uint64_t frame_id, double u_px, double v_px,
                std::optional<double> heading_rad = std::nullopt);
  void sendGoalRaw(const transport::CmdGoal& goal);
  void sendVelocity(double v_mps, double w_radps, bool deadman = true);
  void sendVelocityRaw(const transport::CmdVelocity& cmd);
  void sendControl(transport::CmdControl::Command command, const std::string& mode = {},
                   const core::JointValues& joints = {});
  void sendControlRaw(const transport::CmdControl& cmd);
  void sendLinkReport(const transport::LinkReport& report);
  /// @brief Streams (v, w) with the deadman held at rate_hz until stopJoystick().
  void startJoystick(double v_mps, double w_radps, double rate_hz = 20.0);
  void stopJoystick();
  /// @brief Stops or restarts the heartbeat (a frozen console).
  void setHeartbeat(bool on) { heartbeat_on_.store(on); }

  static double wallNow();

 private:
  void heartbeatLoop();

  ConsoleClientOptions options_;
  std::unique_ptr<transport::Node> node_;
  std::unique_ptr<transport::Writer<transport::CmdGoal>> goal_w_;
  std::unique_ptr<transport::Writer<transport::CmdVelocity>> velocity_w_;
  std::unique_ptr<transport::Writer<transport::CmdControl>> control_w_;
  std::unique_ptr<transport::Writer<transport::Heartbeat>> heartbeat_w_;
  std::unique_ptr<transport::Writer<transport::LinkReport>> link_report_w_;
  std::unique_ptr<transport::Reader<transport::VideoFrame>> video_r_;
  std::unique_ptr<transport::Reader<transport::RobotDescription>> description_r_;
  std::unique_ptr<transport::Reader<transport::NavStatus>> status_r_;
  std::unique_ptr<transport::Reader<transport::Odometry>> odometry_r_;
  std::unique_ptr<transport::Reader<transport::RobotAnnouncement>> robots_r_;
  std::unique_ptr<transport::Reader<transport::Heartbeat>> heartbeat_r_;

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<transport::VideoFrame> frame_;
  std::optional<transport::RobotDescription> description_;
  std::optional<transport::Odometry> odometry_;
  std::vector<transport::NavStatus> statuses_;
  std::set<std::string> announced_, gone_;
  VideoStats video_;
  std::function<void(const transport::VideoFrame&)> frame_sink_;
  transport::HeartbeatExchange exchange_;
  std::string robot_participant_;  ///< the announcer of options_.robot_id
  bool robot_heard_ = false, took_control_ = false;
  std::uint64_t velocity_seq_ = 0, control_seq_ = 0;

  std::atomic<bool> running_{true};
  std::atomic<bool> heartbeat_on_{true};
  std::thread heartbeat_thread_;
  std::atomic<bool> joystick_on_{false};
  std::thread joystick_thread_;
};

}  // namespace clickgo::service
