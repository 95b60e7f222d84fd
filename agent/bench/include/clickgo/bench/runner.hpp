#pragma once
/// @file runner.hpp
/// @brief clickgo-bench's trial runner (docs/CONTRACT.md §Bench command line): the paper's
/// experiments in the simulator, in-process and faster than real time, with a simulated
/// operator clicking the goal.

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "clickgo/agent/clock.hpp"
#include "clickgo/agent/robot_driver.hpp"
#include "clickgo/core/robot_config.hpp"
#include "clickgo/sim/simulator.hpp"
#include "clickgo/sim/world.hpp"

namespace clickgo::bench {

/// @brief How trials are run.
struct RunOptions {
  sim::NoiseKind noise = sim::NoiseKind::ideal;
  std::uint64_t seed = 1;
  double control_period_s = 0.05;  ///< controller tick (20 Hz)
  double settle_s = 0.5;           ///< robot at rest before the click
  std::string navigator_ini;       ///< empty = the default resources/nav/reactive.ini
  std::string ptg_cache_dir;       ///< empty = per-configuration temp dir
  bool use_scan_matching = true;
  bool operator_click = true;  ///< false: the goal is given on the floor (no camera)
  std::string via = "direct";  ///< the rig, for the report: direct | ros2
  /// The controller gives way to people who keep walking (ControllerConfig::give_way, with
  /// the governor's escape_people and a 0.5 m slow zone toward people who stand).
  bool give_way = false;
};

/// @brief What a trial drives: the simulated robot, directly (the simulator is the driver)
/// or through a wire (the simulator served as a ROS 2 robot, the agent's ROS 2 drivers).
/// The control cycle and the simulated operator are the same either way.
class TrialRig {
 public:
  virtual ~TrialRig() = default;
  /// @brief Ground truth (true pose, true camera, contacts, path length).
  virtual sim::Simulator& simulator() = 0;
  /// @brief What the robot's control cycle reads and commands.
  virtual agent::RobotDriver& driver() = 0;
  /// @brief The clock of the driver's stamps.
  virtual const agent::Clock& sensorClock() = 0;
  /// @brief Advances the robot by dt_s; what its sensors produced has reached driver() on
  /// return.
  virtual void step(double dt_s) = 0;
  /// @brief `count` base commands were sent in all: on return they have reached the robot.
  virtual void commandsSent(std::uint64_t count) { (void)count; }
  /// @brief Camera frames arrive with their image (else the bench renders the image when the
  /// navigator wants one, outside the cycle's time).
  virtual bool framesCarryImages() const = 0;
  /// @brief Samples a wire lost (best effort) after the robot settled; 0 directly.
  virtual std::uint64_t samplesLost() const { return 0; }
};

/// @brief Makes the rig of one trial from the world, the robot and the trial's simulator
/// options (noise, seed).
using RigFactory = std::function<std::unique_ptr<TrialRig>(
    const sim::World&, const core::RobotConfig&, const sim::SimOptions&)>;

/// @brief The simulator as the driver, in this thread (the default).
std::unique_ptr<TrialRig> directRig(const sim::World& world, const core::RobotConfig& robot,
                                    const sim::SimOptions& options);

/// @brief One trial (the fields of docs/CONTRACT.md §Bench JSON plus diagnostics).
struct TrialResult {
  double dx_m = 0.0, dy_m = 0.0;  ///< final position error in the goal's frame (truth)
  double dyaw_rad = 0.0;
  double time_s = 0.0;  ///< click to arrival (or to the end of the trial)
  double path_m = 0.0;
  bool collided = false;                      ///< any contact (either kind)
  bool contact_robot_moving = false;          ///< the robot moved into something
  bool contact_robot_still = false;           ///< a person walked into the robot at rest
  std::vector<sim::CollisionEvent> contacts;  ///< the first contact of each kind, in time order
  double t_min_s = 0.0;                       ///< time-optimal straight drive to this goal
  bool success = false;
  std::string reason;                     ///< why it failed, or "" when it succeeded
  std::string final_state;                ///< navigation state at the end
  std::vector<double> cycle_times_s;      ///< wall time of each control cycle
  std::vector<double> cycle_cpu_times_s;  ///< thread CPU time of each control cycle
  double sim_time_s = 0.0;                ///< simulated time of the run
  double wall_time_s = 0.0;               ///< wall time of the run (without the navigator's init)
  double cpu_time_s = 0.0;                ///< thread CPU time of the run (without the init)
  double init_time_s = 0.0;               ///< wall time of the controller construction
  int goal_refinements = 0;               ///< goal refined from closer frames (far clicks)
  std::uint64_t samples_lost = 0;         ///< sensor samples a wire lost (TrialRig)
  double posError() const;
};

/// @brief Summary over trials (the names of docs/CONTRACT.md §Bench JSON).
struct Summary {
  int trials = 0;
  double mean_pos_err_m = 0.0, max_pos_err_m = 0.0, mean_abs_dyaw_rad = 0.0;
  double mean_time_s = 0.0, t_min_s = 0.0, success_rate = 0.0;
  int collisions = 0;
  int contacts_robot_moving = 0;  ///< trials where the robot moved into something
  int contacts_robot_still = 0;   ///< trials where a person walked into the robot at rest
  double cycle_median_ms = 0.0, cycle_p99_ms = 0.0, cycle_max_ms = 0.0;  ///< wall time
  double cycle_cpu_median_ms = 0.0, cycle_cpu_p99_ms = 0.0;              ///< CPU time
  double speed_x_realtime = 0.0;      ///< simulated time / wall time
  double cpu_speed_x_realtime = 0.0;  ///< simulated time / CPU time (unloaded machine)
  double mean_init_s = 0.0;
};

/// @brief The paper's figures for one experiment (computed from its tables 2, 4, 6).
struct PaperFigures {
  std::string table;
  double mean_pos_err_m = 0.0, max_pos_err_m = 0.0;
  std::optional<double> mean_abs_f_rad;
  double mean_time_s = 0.0;
};

/// @brief Time-optimal straight line of `distance_m` under speed and acceleration limits.
double minTime(double distance_m, double max_speed_mps, double max_accel_mps2);

/// @brief Runs one trial on the rig `make_rig` makes (empty: directRig). Never throws for a
/// failing trial (the result says why); throws core::ConfigError for a bad configuration.
TrialResult runTrial(const sim::World& world, const core::RobotConfig& robot,
                     const RunOptions& options, int trial_index, const RigFactory& make_rig = {});

Summary summarize(const sim::World& world, const core::RobotConfig& robot,
                  const std::vector<TrialResult>& trials);

/// @brief The paper's figures for a world name (open_space, doorway, block), if any.
std::optional<PaperFigures> paperFigures(const std::string& world_name);

/// @brief One trial's JSON object (the report's fields, the contacts told apart, diagnostics).
nlohmann::json trialJson(const TrialResult& trial);

/// @brief The reason text of a contact ("contact: the robot moved into obstacle 2 at 0.31 m/s").
std::string contactReason(const sim::CollisionEvent& contact);

nlohmann::json toJson(const sim::World& world, const std::string& robot_file,
                      const RunOptions& options, const std::vector<TrialResult>& trials,
                      const Summary& summary);

/// @brief The human table: ClickGo's figures beside the paper's.
std::string humanTable(const sim::World& world, const Summary& summary);

/// @brief One row per trial in the paper's format (x, y in cm in the goal's frame, f in rad,
/// t in s; Markdown), with the paper's row of the same number beside it on the paper's
/// worlds (Tables 2, 4, 6), so a run can be read against the paper row by row.
std::string paperStyleTable(const sim::World& world, const std::vector<TrialResult>& trials);

}  // namespace clickgo::bench
