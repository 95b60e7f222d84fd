#pragma once
/// @file suite.hpp
/// @brief clickgo-bench --suite: families of worlds generated from the seed, one world per
/// trial, run like the paper's experiments and reported per family.
///
/// Families (what is drawn is in GeneratedWorld::params, so a failure can be reproduced):
/// - `doors`: a wall across the room with a door 0.65-1.0 m wide, its centre -0.6..0.6 m
///   along the wall from the straight line start -> goal, the wall turned up to 45 deg; 30 %
///   "after_turn": the goal 18-26 deg off the robot's heading and the wall 0.8-1.1 m ahead,
///   so the robot turns and meets the door at once.
/// - `people`: people walking at 0.4-1.2 m/s: crossing the line from either side, a pair
///   crossing side by side, one walking head-on toward the robot, one walking into a doorway
///   and standing in it 2-4 s; half the worlds with people that yield, half with people that
///   walk on whatever happens.
/// - `clutter`: 5-9 boxes and cylinders, most beside the line, none on the line of sight to
///   the goal, always a way round them.
/// Every world is written as a world file and read back through sim::loadWorldText (the
/// checks of a loaded world), then passes checkGeneratedWorld (the simulator accepts the
/// start; the goal is in the camera's view with nothing in front of it, the lidar beam toward
/// it is clear, the footprint is free there, and the goal can be reached); a draw that fails
/// is drawn again (attempts counts them).

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "clickgo/bench/runner.hpp"

namespace clickgo::bench {

/// @brief doors, people, clutter.
const std::vector<std::string>& suiteFamilies();

/// @brief One generated world.
struct GeneratedWorld {
  std::string family;
  std::uint64_t seed = 1;
  int index = 0;          ///< trial index
  sim::World world;       ///< as read back from yaml
  std::string yaml;       ///< the world file
  nlohmann::json params;  ///< what was drawn (door width, offset, angle, person speed ...)
  int attempts = 1;       ///< draws until this one passed the checks
};

/// @brief The world of trial `index` of a family; the same for the same (family, seed, index).
/// Throws std::invalid_argument for an unknown family, std::runtime_error when no draw passes
/// the checks (it says the last reason).
GeneratedWorld generateWorld(const std::string& family, std::uint64_t seed, int index,
                             const core::RobotConfig& robot);

/// @brief Why a world is not a fair trial ("" when it is): the robot's start collides, the goal
/// is outside the camera image (20 px margin) or hidden behind something, the lidar beam
/// toward it is blocked, the footprint at the goal is within 0.3 m of an obstacle, or no way
/// leads there (grid search with the footprint's half width plus 4 cm).
std::string checkGeneratedWorld(const sim::World& world, const core::RobotConfig& robot);

/// @brief "doors-s1-t17.yaml".
std::string generatedWorldFileName(const std::string& family, std::uint64_t seed, int index);

/// @brief The trials of one family.
struct FamilyRun {
  std::string family;
  std::vector<GeneratedWorld> worlds;
  std::vector<TrialResult> trials;  ///< trials[i] ran in worlds[i]
};

/// @brief Per-family figures.
struct FamilySummary {
  int trials = 0, successes = 0, arrived = 0;
  int contacts_robot_moving = 0, contacts_robot_still = 0;
  double success_rate = 0.0;
  double mean_pos_err_m = 0.0, max_pos_err_m = 0.0;              ///< over arrived trials
  double mean_time_s = 0.0;                                      ///< over arrived trials
  double mean_time_over_t_min = 0.0, max_time_over_t_min = 0.0;  ///< over arrived trials
  double cycle_cpu_p99_ms = 0.0, cycle_p99_ms = 0.0;
};

/// @brief Runs `trials` trials of the family (only trial `only_trial` when >= 0), writing each
/// world to `write_world_dir` when not empty; `progress` is told after each trial.
FamilyRun runFamily(
    const std::string& family, const core::RobotConfig& robot, const RunOptions& options,
    int trials, int only_trial, const std::string& write_world_dir, const RigFactory& rig = {},
    const std::function<void(const GeneratedWorld&, const TrialResult&)>& progress = {});

FamilySummary summarizeFamily(const FamilyRun& run);

/// @brief The command that runs trial `index` of the family again.
std::string rerunCommand(const std::string& family, const RunOptions& options, int index);

/// @brief The family's table (success, contacts of both kinds, error, time / t_min; a row per
/// variant) and how to re-run a failed trial.
std::string familyTable(const FamilyRun& run, const FamilySummary& summary,
                        const RunOptions& options);

/// @brief The family's JSON: every trial as runner's trialJson plus its index, world file
/// name, drawn parameters and re-run command; the summary.
nlohmann::json familyJson(const FamilyRun& run, const FamilySummary& summary,
                          const RunOptions& options, const std::string& robot_file);

}  // namespace clickgo::bench
