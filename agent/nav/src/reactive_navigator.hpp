#pragma once
/// @file reactive_navigator.hpp
/// @brief Private wrapper of MRPT's CReactiveNavigationSystem (no MRPT type leaks out).
///
/// Handles the MRPT 2.5.8 pitfalls of notes/mrpt-nav.md: first-step exprtk exception
/// (warm-up step), targets beyond ref_distance (carrot), errors that never reach NAV_ERROR
/// (own detection), timeout without stop (we stop), world-frame velocities, simulated
/// mrpt::Clock and navigation time on our clock, console noise.

#include <memory>
#include <string>
#include <vector>

#include "clickgo/core/robot_config.hpp"
#include "clickgo/core/types.hpp"

namespace clickgo::nav {

/// @brief Values of the [ClickGo] section of the navigator ini.
struct NavTuning {
  double carrot_ratio = 0.75;
  double approach_radius_m = 1.0;
  double target_allowed_distance_m = 0.15;
  double stuck_timeout_s = 10.0;
  double stuck_progress_m = 0.05;
  double clearance_margin_m = 0.03;
};

/// @brief Outcome of one navigator step.
struct NavStep {
  enum class Kind { navigating, reached, failed } kind = Kind::navigating;
  double v_mps = 0.0;
  double w_radps = 0.0;
  std::string reason;
  bool apparent_collision = false;  ///< an obstacle point inside the robot shape
};

class ReactiveNavigator {
 public:
  /// Loads the ini, injects footprint and limits, initializes the PTGs (cache dir per
  /// configuration) and runs the warm-up step. Throws core::ConfigError.
  ReactiveNavigator(const core::RobotConfig& robot, const std::string& ini_path,
                    const std::string& cache_dir);
  ~ReactiveNavigator();
  ReactiveNavigator(const ReactiveNavigator&) = delete;
  ReactiveNavigator& operator=(const ReactiveNavigator&) = delete;

  const NavTuning& tuning() const;
  double refDistance() const;

  /// @brief Robot state for the next step (odometry frame) and obstacles (base frame, now).
  void setState(double now_s, const core::Pose2D& pose, double v_mps, double w_radps);
  void setObstacles(const std::vector<Eigen::Vector2d>& points_base, double z_m, bool valid);

  /// @brief Starts navigating to a target in the odometry frame (fed as a carrot).
  void navigateTo(const core::Pose2D& target_odom);
  /// @brief Stops navigating (no command).
  void cancel();
  bool active() const;
  /// @brief One navigationStep(); never throws.
  NavStep step();
  /// @brief The chosen PTG trajectory of the last step, odometry frame.
  std::vector<core::Pose2D> plannedPath() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clickgo::nav
