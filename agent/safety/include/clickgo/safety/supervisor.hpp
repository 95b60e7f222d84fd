#pragma once
/// @file supervisor.hpp
/// @brief The arbitration rules between joystick, click goal, link and sensors, on top of
/// the governor and the monitors. The agent service feeds it DDS input and sensor data and
/// asks it, every control cycle, what to send to the base.
///
/// Rules:
/// - Motion needs the console link up. Link loss stops the robot at once and asks the caller
///   to suspend the click goal (resumed only by the operator: cmd_control resume).
/// - Joystick input (deadman held, non-zero) cancels a click goal: the operator always wins.
/// - A joystick stream that stops for 0.3 s (or misses the DDS deadline) stops the robot.
/// - No lidar scan for 0.5 s stops the robot ("lidar_stale").
/// - Commands are never replayed: see ReplayGuard.
/// - Every output passes the VelocityGovernor.
/// Not thread-safe: the service serializes calls.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "clickgo/agent/clock.hpp"
#include "clickgo/safety/monitors.hpp"
#include "clickgo/safety/velocity_governor.hpp"

namespace clickgo::safety {

struct SafetyConfig {
  GovernorConfig governor;
  double command_timeout_s = 0.3;  ///< joystick watchdog
  double link_timeout_s = 0.4;     ///< console heartbeat silence -> link lost
  double lidar_stale_s = 0.5;      ///< no scan -> stop
  double max_command_age_s = 0.5;  ///< older commands (sender clock + offset) are dropped
  double joystick_epsilon = 1e-3;  ///< |v| or |w| above this counts as input
};

/// @brief One joystick command as received (stamp on the sender's clock).
struct JoystickInput {
  double stamp_s = 0.0;
  std::uint64_t seq = 0;
  double v_mps = 0.0;
  double w_radps = 0.0;
  bool deadman = false;
};

enum class ControlMode { click, joystick };
/// @brief "click" or "joystick".
const char* controlModeName(ControlMode m);

/// @brief A link or stop event, for logs ({"event":"link"} / {"event":"stop"}).
struct SafetyEvent {
  enum class Kind { link, stop } kind = Kind::stop;
  std::string value;  ///< link: "up" / "lost"; stop: the cause
};

/// @brief What to do this cycle.
struct SafetyOutput {
  double v_mps = 0.0;
  double w_radps = 0.0;
  Limit limit = Limit::none;
  std::string stop_cause;      ///< non-empty while held stopped for that reason
  bool cancel_goal = false;    ///< joystick took over: cancel the click goal now
  bool suspend_goal = false;   ///< link lost: suspend the click goal now
  bool from_joystick = false;  ///< the output is the governed joystick command
};

class Supervisor {
 public:
  /// @param clock injected clock (timeouts)
  /// @param wall local wall clock (system seconds), to age sender-stamped commands
  /// @param sensor_clock clock of the sensor stamps (lidar staleness, governor slewing);
  ///        nullptr = clock. The agent runs link and command timeouts on the steady clock and
  ///        sensors on the simulator's clock, which runs faster with --realtime-factor.
  Supervisor(const agent::Clock& clock, const agent::Clock& wall, core::Polygon2D footprint_m,
             SafetyConfig config, const agent::Clock* sensor_clock = nullptr);

  // ----- link -----
  /// @brief A console heartbeat (its send stamp, console clock) arrived now.
  void onHeartbeat(double sender_send_stamp_s);
  /// @brief The console echoed our heartbeat: NTP stamps t1..t4 (t4 local receive).
  void onHeartbeatEcho(double t1, double t2, double t3, double t4);
  void onLiveliness(bool alive);
  void onHeartbeatMatched(int matched_writers);
  /// @brief The cmd_velocity deadline passed without a sample: the stream stopped.
  void onCommandDeadlineMissed();

  // ----- sensors -----
  void onScan(const agent::LidarScan& scan);

  // ----- operator -----
  /// @brief A joystick command; accepted ones drive the robot until the next or the watchdog.
  Admission onJoystick(const JoystickInput& cmd);
  /// @brief Admission of a click goal (goal id is not a sequence number).
  Admission admitGoal(double sender_stamp_s);
  /// @brief Admission of a control command.
  Admission admitControl(double sender_stamp_s, std::uint64_t seq);
  /// @brief Operator stop (cmd_control stop): drop the joystick command, hold zero.
  void operatorStop();
  void setMode(ControlMode mode) { mode_ = mode; }
  ControlMode mode() const { return mode_; }

  // ----- periodic -----
  /// @brief One control cycle with the navigation command; goal_active when a click goal
  /// is navigating or aligning. Never throws.
  SafetyOutput update(double nav_v_mps, double nav_w_radps, bool goal_active);
  /// @brief Link and stop events since the last call. A stop event is raised whenever the
  /// cause changes, except that an `obstacle` stop that flickers (the governor letting a
  /// creeping turn through between stops) is raised again only after `obstacle` has been
  /// clear for kStopEventRearm_s, so the log says what happened, not every control cycle.
  /// Every other cause (operator, watchdog, link_lost, lidar_stale) is always raised.
  std::vector<SafetyEvent> takeEvents();
  static constexpr double kStopEventRearm_s = 1.0;

  LinkState link() const { return link_.state(); }
  std::optional<double> clockOffset() const { return offset_.offset(); }
  std::optional<double> rtt() const { return offset_.rtt(); }
  const VelocityGovernor& governor() const { return governor_; }
  bool lidarStale() const { return lidar_.stale(sensor_.now_s()); }

 private:
  void updateLink(double now_s, SafetyOutput& out);
  void setCause(const std::string& cause);

  const agent::Clock& clock_;
  const agent::Clock& wall_;
  const agent::Clock& sensor_;
  SafetyConfig config_;
  VelocityGovernor governor_;
  CommandWatchdog watchdog_;
  StalenessMonitor lidar_;
  LinkMonitor link_;
  ClockOffsetEstimator offset_;
  ReplayGuard joystick_guard_;
  ReplayGuard goal_guard_;
  ReplayGuard control_guard_;
  std::optional<JoystickInput> joystick_;
  bool joystick_moving_ = false;  ///< the last accepted joystick command asked for motion
  bool takeover_pending_ = false;
  std::uint64_t goal_seq_ = 0;
  LinkState last_link_ = LinkState::never;
  ControlMode mode_ = ControlMode::click;
  std::string cause_;
  std::optional<double> obstacle_cleared_s_;  ///< when an obstacle stop last ended
  std::vector<SafetyEvent> events_;
};

}  // namespace clickgo::safety
