#pragma once
/// @file person_yield.hpp
/// @brief Getting out of a walking person's way: when a tracked person's predicted sweep
/// (constant velocity over horizon_s) reaches the robot even if it stands still, stopping is
/// not enough (someone who keeps walking walks into it), so the robot leaves the sweep.
///
/// Escapes are sampled: a travel direction (every direction_step_rad round the robot),
/// driven forward or backward, over one of a few lengths. Each is simulated with the command
/// law the robot then follows (turn in place onto the direction while it is more than
/// turn_first_rad off, then drive along it; the robot's speed, turn rate and accelerations)
/// for horizon_s, the person moving at constant velocity meanwhile, the robot standing once
/// its length is driven. An escape is clear when the footprint keeps margin_m from every
/// person all that time, and possible when the turn and the straight run are free of lidar
/// points (static_margin_m). Of the clear escapes the one chosen keeps most room to the
/// people (up to comfort_m), goes most toward the goal and drives least. The choice is kept
/// while it stays clear. When none is clear the robot stands still (then at least it is not
/// what moves into anyone), unless it is already following an escape: then it keeps to it,
/// or to another whose first loss of margin comes switch_gain_s later (the safety governor
/// still stops it in time if the person comes anyway).
///
/// The yield ends when standing still keeps clear for horizon_s + end_extra_s; then the
/// navigator goes on to the goal (the safety governor stops it short of a person's line while
/// they cross it).
///
/// Everything is in the robot's base frame now (x forward, y left). Pure; never throws.

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <vector>

#include "clickgo/core/types.hpp"

namespace clickgo::nav {

struct YieldConfig {
  double horizon_s = 2.5;    ///< how far ahead a person's sweep is followed
  double end_extra_s = 0.5;  ///< the yield ends when standing is clear this much longer
  double margin_m = 0.15;    ///< kept between the footprint and a person
  double comfort_m = 0.45;   ///< more room than this is not preferred
  double step_s = 0.1;       ///< simulation step
  double direction_step_rad = core::degToRad(15.0);
  double turn_first_rad = core::degToRad(25.0);  ///< farther off: turn in place first
  double static_margin_m = 0.05;                 ///< kept from lidar points
  std::vector<double> lengths_m{0.5, 0.9, 1.4};  ///< escape lengths tried
  /// When no escape is clear, the one followed is kept unless another loses the margin this
  /// much later.
  double switch_gain_s = 0.3;
};

struct YieldLimits {
  double max_speed_mps = 0.4;
  double max_turn_rate_radps = core::degToRad(90.0);
  double max_accel_mps2 = 0.5;
  double max_turn_accel_radps2 = core::degToRad(180.0);
};

/// A person as the tracker predicts them (base frame now).
struct YieldPerson {
  Eigen::Vector2d position_m{0.0, 0.0};
  Eigen::Vector2d velocity_mps{0.0, 0.0};
  double radius_m = 0.25;
};

/// One escape: travel direction (base frame), forward or backward, length.
struct Escape {
  double direction_rad = 0.0;  ///< where the robot travels (for reverse: behind the heading)
  bool reverse = false;
  double length_m = 0.0;
};

/// How an escape fares over the horizon.
struct EscapeOutcome {
  bool possible = false;           ///< turn and run free of lidar points
  double min_clearance_m = 0.0;    ///< nearest any person comes to the footprint (minus radius)
  double first_violation_s = 0.0;  ///< first time clearance < margin (inf: never)
  double progress_m = 0.0;         ///< toward the goal at the end
  double driven_m = 0.0;
};

struct YieldCommand {
  bool active = false;  ///< yielding: send (v, w) instead of the navigator's command
  double v_mps = 0.0;
  double w_radps = 0.0;
  bool clear = false;  ///< the escape followed keeps clear over the horizon
  Escape escape;
};

class PersonYield {
 public:
  PersonYield(core::Polygon2D footprint_m, YieldLimits limits, YieldConfig config = {});

  /// When (s from now) a person first comes within margin_m of the robot standing still,
  /// within horizon_s (infinity: never). Only people who move count as a sweep; a person
  /// already within the margin gives 0.
  double standingHitTime(const std::vector<YieldPerson>& people, double horizon_s = -1.0) const;
  /// The outcome of an escape from rest-ish state (v, w now) against people and lidar points.
  EscapeOutcome evaluate(const Escape& e, const std::vector<YieldPerson>& people,
                         const std::vector<Eigen::Vector2d>& obstacles, double v_mps,
                         double w_radps, const Eigen::Vector2d& goal_base) const;
  /// One control cycle. `pose_odom`: the robot's pose (to keep the choice across cycles);
  /// `goal_base`: the goal in the base frame.
  YieldCommand update(const core::Pose2D& pose_odom, const std::vector<YieldPerson>& people,
                      const std::vector<Eigen::Vector2d>& obstacles, double v_mps, double w_radps,
                      const Eigen::Vector2d& goal_base);
  bool active() const { return active_; }
  void reset();

  const YieldConfig& config() const { return config_; }

 private:
  double clearanceAt(const core::Pose2D& pose, const std::vector<YieldPerson>& people,
                     double t_s) const;
  bool runIsFree(const Escape& e, const std::vector<Eigen::Vector2d>& obstacles) const;
  /// The command law of an escape at `at` (relative to where it starts), `travelled_m` along.
  void commandFor(const Escape& e, const core::Pose2D& at, double travelled_m, double& v_out,
                  double& w_out) const;

  core::Polygon2D footprint_m_;
  double radius_m_ = 0.0;
  double half_width_m_ = 0.0, front_m_ = 0.0, rear_m_ = 0.0;
  YieldLimits limits_;
  YieldConfig config_;
  bool active_ = false;
  std::optional<Escape> chosen_;  ///< direction in the odometry frame
  core::Pose2D chosen_from_;      ///< where the robot was when it was chosen (odometry)
};

}  // namespace clickgo::nav
