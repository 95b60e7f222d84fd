#pragma once
/// @file passage_guide.hpp
/// @brief Through narrow passages (doors) aligned, recovery before failure.
///
/// A LocalGrid (odometry frame) is filled from the scans while a goal is active; at a lower
/// rate than the control cycle the grid is searched from the robot to the goal. When the way
/// leads through a narrow passage, the guide first sends the reactive navigator to a point on
/// the passage's axis before it (`via`), then drives itself along the axis through the
/// opening to a point after it (`drive`: turn in place onto the axis, follow the axis line,
/// every step checked against the scan), then hands back (`none`: the navigator goes on to
/// the goal). When progress stops it backs up, raises the cost of the passage where it got
/// stuck and plans again (the other side, another opening); after the last attempt, or when no
/// way is left, it fails with a reason naming what blocked.

#include <optional>
#include <string>
#include <vector>

#include "clickgo/agent/robot_driver.hpp"
#include "clickgo/core/robot_config.hpp"
#include "clickgo/nav/local_grid.hpp"

namespace clickgo::nav {

struct PassageGuideConfig {
  double resolution_m = 0.05;
  double grid_margin_m = 1.5;    ///< the grid covers robot and goal with this margin
  double plan_period_s = 0.5;    ///< grid search at most this often
  double narrow_extra_m = 0.45;  ///< passage: both sides closer than half width + this
  double lookahead_m = 4.0;      ///< passages farther along the path are not handled yet
  double pre_distance_m = 0.6;   ///< the point on the axis before the opening
  double post_distance_m = 0.5;  ///< the point on the axis after it
  double traverse_speed_mps = 0.25;
  double backup_m = 0.3;       ///< recovery: back up this far (when the way back is clear)
  double no_progress_s = 6.0;  ///< towards the point before the opening or through it
  double no_path_s = 2.0;      ///< no way in the grid for this long: recovery
  int max_attempts = 3;        ///< recoveries before failing
};

struct GuideCommand {
  enum class Kind {
    none,   ///< navigate to the goal as usual
    via,    ///< navigate to `via` instead of the goal
    drive,  ///< send (v, w) as is
    failed  ///< give up: `reason`
  } kind = Kind::none;
  core::Pose2D via;
  double v_mps = 0.0;
  double w_radps = 0.0;
  std::string reason;
  bool progress = false;  ///< the guide made progress (the stuck timer restarts)
};

class PassageGuide {
 public:
  enum class Stage { inactive, free, to_pre, traverse, backing };

  PassageGuide(const core::RobotConfig& robot, PassageGuideConfig config = {});

  /// A new goal (odometry frame): a fresh grid around the robot and the goal.
  void start(const core::Pose2D& pose, const core::Pose2D& goal);
  void stop();
  /// The goal moved (refinement): the same grid, planned again.
  void moveGoal(const core::Pose2D& goal);
  /// The robot was driven by something else for a while (it gave way to a person): the same
  /// grid, planned again from where it is, its timers restarted; a passage it was driving
  /// through is approached again.
  void resumeAfterPause();
  /// A scan taken at `scan_pose` (odometry frame). `person_beams` (empty, or one flag per
  /// beam of the scan): beams that end on a person (PeopleTracker::personBeams) only clear the
  /// grid, so a person in a doorway is not a wall in the search.
  void onScan(const agent::LidarScan& scan, const core::Pose2D& scan_pose,
              const std::vector<bool>& person_beams = {});
  /// One control cycle. `obstacles_base`: the latest scan's points in the base frame now.
  GuideCommand update(double now_s, const core::Pose2D& pose, double v_mps, double dt_s,
                      const std::vector<Eigen::Vector2d>& obstacles_base);

  Stage stage() const { return stage_; }
  const LocalGrid& grid() const { return grid_; }
  const std::vector<Eigen::Vector2d>& path() const { return path_; }
  std::optional<Passage> passage() const { return passage_; }
  int attempts() const { return attempts_; }

 private:
  void plan(double now_s, const Eigen::Vector2d& p);
  void chooseStage(const Eigen::Vector2d& p);
  GuideCommand recover(double now_s, const core::Pose2D& pose, const std::string& what);
  GuideCommand traverse(double now_s, const core::Pose2D& pose, double v_mps, double dt_s,
                        const std::vector<Eigen::Vector2d>& obstacles_base);
  bool pathIsClear(const core::Pose2D& pose, double v_mps, double w_radps,
                   const std::vector<Eigen::Vector2d>& obstacles_base) const;
  void resetGrid(const Eigen::Vector2d& a, const Eigen::Vector2d& b);

  core::RobotConfig robot_;
  PassageGuideConfig config_;
  PlanParams plan_params_;
  double half_width_m_ = 0.2, half_length_m_ = 0.22, radius_m_ = 0.3;
  LocalGrid grid_;
  Stage stage_ = Stage::inactive;
  core::Pose2D goal_;
  std::vector<Eigen::Vector2d> path_;
  std::optional<Passage> passage_;
  std::vector<Passage> passed_;
  double last_plan_s_ = -1e9;
  bool need_plan_ = true;
  double no_path_since_s_ = -1.0;
  double stage_best_m_ = 0.0, stage_best_s_ = 0.0;
  double blocked_since_s_ = -1.0;
  core::Pose2D backing_from_;
  double backing_until_s_ = 0.0;
  int attempts_ = 0;
  std::string last_failure_;
};

}  // namespace clickgo::nav
