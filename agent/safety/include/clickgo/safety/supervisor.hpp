#pragma once
/// @file supervisor.hpp
/// @brief The arbitration rules between joystick, click goal, link and sensors, on top of
/// the governor and the monitors. The agent service feeds it DDS input and sensor data and
/// asks it, every control cycle, what to send to the base.
///
/// Rules:
/// - Motion needs the link of the console in control up (setLink: who is in control, and
///   whether a command is admitted at all, is the service's ControlArbiter). Link loss stops
///   the robot at once and asks the caller to suspend the click goal (resumed only by the
///   console in control: cmd_control resume).
/// - Joystick input (deadman held, non-zero) cancels a click goal: the operator always wins.
/// - A joystick stream that stops for 0.3 s (or misses the DDS deadline) stops the robot.
/// - No lidar scan for 0.5 s stops the robot ("lidar_stale"); no odometry for 0.25 s
///   ("odometry_stale").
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
  double lidar_stale_s = 0.5;      ///< no scan -> stop
  double odometry_stale_s = 0.25;  ///< no odometry -> stop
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

using core::ControlMode;  // one definition with the console (core/states.hpp)
using core::controlModeName;

/// @brief A stop event, for logs ({"event":"stop","cause":...}).
struct SafetyEvent {
  enum class Kind { stop } kind = Kind::stop;
  std::string value;  ///< the cause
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
  /// @param sensor_clock clock of the sensor stamps (lidar staleness, governor slewing);
  ///        nullptr = clock. The agent runs link and command timeouts on the steady clock and
  ///        sensors on the simulator's clock, which runs faster with --realtime-factor.
  Supervisor(const agent::Clock& clock, core::Polygon2D footprint_m, SafetyConfig config,
             const agent::Clock* sensor_clock = nullptr);

  // ----- link -----
  /// @brief The link of the console in control now (never: nobody in control yet).
  void setLink(LinkState controller_link) { link_ = controller_link; }
  /// @brief The controller's cmd_velocity stream missed its deadline: the stream stopped.
  void onCommandDeadlineMissed();

  // ----- sensors -----
  void onScan(const agent::LidarScan& scan);
  /// @brief The people being tracked (base frame now): the governor keeps every command
  /// out of their way (VelocityGovernor::setPeople).
  void setPeople(std::vector<MovingDisc> people) { governor_.setPeople(std::move(people)); }
  /// @brief A new odometry sample arrived.
  void onOdometry() { odometry_.onSample(sensor_.now_s()); }

  // ----- operator -----
  /// @brief An admitted joystick command of the console in control: it drives the robot
  /// until the next or the watchdog. Ignored while the link is not up.
  void onJoystick(const JoystickInput& cmd);
  /// @brief Control changed hands: the previous controller's joystick command is dropped.
  void dropJoystick();
  /// @brief Operator stop (cmd_control stop): drop the joystick command, hold zero.
  void operatorStop();
  void setMode(ControlMode mode) { mode_ = mode; }
  ControlMode mode() const { return mode_; }

  // ----- periodic -----
  /// @brief One control cycle with the navigation command; goal_active when a click goal
  /// is navigating or aligning. Never throws.
  SafetyOutput update(double nav_v_mps, double nav_w_radps, bool goal_active);
  /// @brief Stop events since the last call. A stop event is raised whenever the
  /// cause changes, except that an `obstacle` stop that flickers (the governor letting a
  /// creeping turn through between stops) is raised again only after `obstacle` has been
  /// clear for kStopEventRearm_s, so the log says what happened, not every control cycle.
  /// Every other cause (operator, watchdog, link_lost, lidar_stale) is always raised.
  std::vector<SafetyEvent> takeEvents();
  static constexpr double kStopEventRearm_s = 1.0;

  LinkState link() const { return link_; }
  const VelocityGovernor& governor() const { return governor_; }
  bool lidarStale() const { return lidar_.stale(sensor_.now_s()); }

 private:
  void updateLink(SafetyOutput& out);
  void setCause(const std::string& cause);

  const agent::Clock& clock_;
  const agent::Clock& sensor_;
  SafetyConfig config_;
  VelocityGovernor governor_;
  CommandWatchdog watchdog_;
  StalenessMonitor lidar_;
  StalenessMonitor odometry_;
  LinkState link_ = LinkState::never;
  std::optional<JoystickInput> joystick_;
  bool joystick_moving_ = false;  ///< the last accepted joystick command asked for motion
  bool takeover_pending_ = false;
  LinkState last_link_ = LinkState::never;
  ControlMode mode_ = ControlMode::click;
  std::string cause_;
  std::optional<double> obstacle_cleared_s_;  ///< when an obstacle stop last ended
  std::vector<SafetyEvent> events_;
};

}  // namespace clickgo::safety
