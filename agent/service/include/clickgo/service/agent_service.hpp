#pragma once
/// @file agent_service.hpp
/// @brief The agent service: owns the simulator, the navigation controller, the safety
/// supervisor and the DDS node, and runs them (docs/CONTRACT.md §Agent command line, §Agent
/// events, §Control rules, §DDS topics and QoS).
///
/// Threads: a control thread steps the simulator against the steady clock scaled by the
/// realtime factor, feeds sensors to navigation and safety, ticks navigation at 20 Hz (and at
/// once when a goal arrives), sends the governed command to the base and publishes telemetry;
/// a video thread encodes and publishes JPEG frames; Fast DDS threads only validate input and
/// hand it to the control thread.

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "clickgo/core/types.hpp"
#include "clickgo/cycle/control_cycle.hpp"
#include "clickgo/hardware/hardware_driver.hpp"
#include "clickgo/service/agent_options.hpp"

namespace clickgo::service {

/// @brief A consistent view of the agent for tests and tools.
struct AgentSnapshot {
  double sim_time_s = 0.0;
  core::Pose2D true_pose;        ///< simulator ground truth (world frame)
  double commanded_v_mps = 0.0;  ///< last command sent to the base
  double commanded_w_radps = 0.0;
  double true_v_mps = 0.0;  ///< odometry speed of the base
  std::string nav_state;    ///< state word (docs/CONTRACT.md §Agent events)
  std::uint64_t goal_id = 0;
  std::string link;  ///< the controller's link: "never" (nobody in control), "up", "lost"
  std::string controller_id;  ///< name of the console in control, empty when none
  std::size_t consoles = 0;   ///< consoles heard recently
  std::uint64_t commands_refused = 0;
  double last_stop_applied_s = 0.0;  ///< steady seconds of the last `stop` applied
  std::string stop_cause;
  std::string mode;  ///< "click" or "joystick"
  std::uint64_t frames_published = 0;
  std::uint64_t jpeg_bytes_total = 0;
  std::uint64_t goals_refused = 0;
  std::string last_refusal;
  bool collided = false;
  /// Steady-clock seconds of the last goal received and of the first non-zero motion
  /// command after it (0 if none): the click -> motion latency.
  double last_goal_received_s = 0.0;
  double first_motion_after_goal_s = 0.0;
};

class AgentService {
 public:
  /// @brief Loads the robot and world files and creates the DDS node and endpoints.
  /// Throws core::ConfigError (file and key) or transport::TransportError.
  /// @param log where JSON lines go with log_json (stdout in the program)
  AgentService(const AgentOptions& options, std::ostream& log);
  /// @brief On a real robot: the streams of `parts` instead of the simulator (the world
  /// file is not read). Throws as above, and std::invalid_argument for missing parts.
  AgentService(const AgentOptions& options, std::ostream& log, hardware::HardwareParts parts);
  ~AgentService();  ///< stop(), then tears down every DDS entity
  AgentService(const AgentService&) = delete;
  AgentService& operator=(const AgentService&) = delete;

  /// @brief Starts the control and video threads.
  void start();
  /// @brief Stops the robot, logs {"event":"stop","cause":"shutdown"}, joins the threads.
  /// The DDS node stays until destruction. Idempotent.
  void stop();

  AgentSnapshot snapshot() const;
  /// @brief On a real robot: waits up to timeout_s until every stream has delivered, then
  /// logs {"event":"hardware_ready",...} (ok) and returns what was found. In simulation:
  /// ok at once.
  hardware::StreamReport waitForHardware(double timeout_s);
  /// @brief Steady seconds between the control iterations since the last call (figures).
  std::vector<double> takeControlPeriods();
  /// @brief The control cycle's timings since the last call (figures): computation, age of
  /// each odometry sample when a cycle took it, the steady time of each base command.
  cycle::CycleTimings takeCycleTimings();
  const std::string& robotId() const;
  /// @brief A world point's pixel in the true camera now (tests: where to click).
  bool truePixelOf(const Eigen::Vector2d& world_point_m, core::Pixel* pixel) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// @brief Another agent already announces this robot id on the domain (exit 2).
class DuplicateRobotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// @brief The whole program: parse, run until SIGINT/SIGTERM, exit code (0, 2 for usage or
/// configuration errors).
int runAgentMain(int argc, const char* const* argv);

}  // namespace clickgo::service
