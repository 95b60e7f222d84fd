#pragma once
/// @file control_cycle.hpp
/// @brief The control cycle of the robot, written once: the driver's sensors into the
/// navigator and the safety supervisor, the navigator's command through the supervisor
/// (joystick, link, stale sensors, velocity governor) and out to the driver.
///
/// The agent service runs it on any RobotDriver (the simulator, a real robot), clickgo-bench
/// and the navigation tests run the very same cycle on the simulator, so the bench's figures
/// include safety. A cycle is two calls so the caller can act between them (the agent decides
/// who is in control after the sensors are read and before safety decides):
///
///   sense()  driver → controller and supervisor (odometry, scan, frame), returned for
///            publishing;
///   act()    the navigator's tick when due (every nav_period_s of the sensor clock, or now),
///            the supervisor's decision, goal cancelled/suspended when it says so, the base
///            command.
///
/// Not thread-safe: the caller serializes calls (the agent holds its mutex).

#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "clickgo/agent/clock.hpp"
#include "clickgo/agent/robot_driver.hpp"
#include "clickgo/core/robot_config.hpp"
#include "clickgo/nav/controller.hpp"
#include "clickgo/safety/supervisor.hpp"

namespace clickgo::cycle {

struct CycleConfig {
  nav::ControllerConfig controller;
  safety::SafetyConfig safety;  ///< see safetyConfigFor()
  double nav_period_s = 0.05;   ///< navigator tick on the sensor clock (20 Hz)
};

/// @brief The safety configuration of a robot file (governor limits from the robot).
safety::SafetyConfig safetyConfigFor(const core::RobotConfig& robot);

/// @brief What sense() read from the driver this cycle.
struct Sensed {
  std::optional<agent::OdometrySample> odometry;  ///< the latest sample (new or not)
  bool new_odometry = false;                      ///< its stamp changed since last cycle
  std::optional<agent::LidarScan> scan;           ///< a new scan
  std::optional<agent::CameraFrame> frame;        ///< a new frame
};

/// @brief What act() did.
struct CycleOutput {
  safety::SafetyOutput safety;  ///< what the base was sent, and why
  nav::VelocityCommand nav;     ///< the navigator's command (from its last tick)
  bool ticked = false;          ///< the navigator ticked in this cycle
  bool goal_changed = false;    ///< safety cancelled or suspended the goal
};

/// @brief Timing of recent cycles (bounded: the oldest are dropped past kMaxKept).
struct CycleTimings {
  std::vector<double> compute_s;       ///< steady seconds of sense() + act() up to the base command
                                       ///< (frame hook excluded)
  std::vector<double> odometry_age_s;  ///< sensor-clock age of each new odometry sample when
                                       ///< the cycle took it (sample stamp → cycle)
  std::vector<double> command_steady_s;  ///< steady time just before each base command
  static constexpr std::size_t kMaxKept = 200000;
};

class ControlCycle {
 public:
  /// @param steady clock of the supervisor's command and link timeouts
  /// @param sensor_clock clock of the driver's stamps (navigation, sensor staleness)
  /// Throws core::ConfigError for a bad navigator configuration.
  ControlCycle(agent::RobotDriver& driver, const core::RobotConfig& robot,
               const agent::Clock& steady, const agent::Clock& sensor_clock,
               const CycleConfig& config);

  /// @brief Called with each new frame before the controller sees it (the bench renders the
  /// image there when the controller wants it); its time is not counted in the cycle.
  void setFrameHook(std::function<void(agent::CameraFrame&)> hook) {
    frame_hook_ = std::move(hook);
  }

  const Sensed& sense();
  const CycleOutput& act(bool tick_now = false);
  /// @brief sense() then act().
  const CycleOutput& run(bool tick_now = false);

  /// @brief Stops the base now (zero command) and forgets the navigator's last command.
  void halt();

  nav::Controller& controller() { return controller_; }
  const nav::Controller& controller() const { return controller_; }
  safety::Supervisor& supervisor() { return supervisor_; }
  const safety::Supervisor& supervisor() const { return supervisor_; }
  agent::RobotDriver& driver() { return driver_; }
  const Sensed& sensed() const { return sensed_; }
  const CycleOutput& output() const { return output_; }
  /// @brief The last base command (after safety).
  double commandedV_mps() const { return commanded_v_mps_; }
  double commandedW_radps() const { return commanded_w_radps_; }

  CycleTimings takeTimings();

 private:
  template <typename T>
  static void keep(std::vector<T>& v, T value);

  agent::RobotDriver& driver_;
  const agent::Clock& steady_;
  const agent::Clock& sensor_;
  CycleConfig config_;
  nav::Controller controller_;
  safety::Supervisor supervisor_;
  std::function<void(agent::CameraFrame&)> frame_hook_;
  Sensed sensed_;
  CycleOutput output_;
  std::optional<double> last_odom_stamp_s_;
  double next_nav_tick_s_ = -1e300;
  double sense_compute_s_ = 0.0;
  double commanded_v_mps_ = 0.0, commanded_w_radps_ = 0.0;
  CycleTimings timings_;
};

}  // namespace clickgo::cycle
