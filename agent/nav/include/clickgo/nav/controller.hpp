#pragma once
/// @file controller.hpp
/// @brief The click-to-goal pipeline and navigation, as one object the agent service and the
/// bench drive: push sensor data in, call tick(), send the returned command through safety.
///
/// Frames: "odom" is the corrected odometry frame (wheel odometry + ICP scan matching);
/// goals are held in it. Everything is on the injected clock; nothing here sleeps or spawns
/// threads, so tests and the bench run faster than real time and deterministically.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "clickgo/agent/clock.hpp"
#include "clickgo/agent/robot_driver.hpp"
#include "clickgo/core/projection.hpp"
#include "clickgo/core/robot_config.hpp"
#include "clickgo/core/states.hpp"
#include "clickgo/tracking/people_tracker.hpp"

namespace clickgo::nav {

/// The navigation states (one definition with the console: core/states.hpp).
using core::NavState;
using core::navStateName;

/// A click on a video frame.
struct ClickGoal {
  std::uint64_t goal_id = 0;
  std::uint64_t frame_id = 0;
  core::Pixel pixel;
  std::optional<double> heading_rad;  ///< final heading in the clicked frame's base frame
};

struct GoalResult {
  bool accepted = false;
  core::Refusal refusal = core::Refusal::none;
  std::string message;
  core::Pose2D goal_odom;  ///< valid when accepted
};

struct NavStatusInfo {
  std::uint64_t goal_id = 0;
  NavState state = NavState::idle;
  std::string reason;
  core::Pose2D goal_odom;
  double distance_left_m = 0.0;
  int goal_refinements = 0;  ///< times the goal was refined from a closer frame (this goal)
};

struct VelocityCommand {
  double v_mps = 0.0;
  double w_radps = 0.0;
};

struct ControllerConfig {
  std::string navigator_ini;   ///< MRPT config (resources/nav/reactive.ini)
  std::string ptg_cache_dir;   ///< empty = the user's cache dir, per configuration
  double stale_frame_s = 2.0;  ///< older frames are refused as stale_frame
  double goal_tolerance_m = 0.01;
  double heading_tolerance_rad = 0.02;
  double lidar_stale_s = 0.5;  ///< no scan for this long: stop, reason "lidar stale"
  bool use_scan_matching = true;
  /// Refine far clicked goals (>= 2.5 m) from closer frames while driving (goal_refiner.hpp);
  /// needs frames with images (onFrame) at the clicked frame and as the robot gets closer.
  bool refine_goal = true;
  /// Follow moving obstacles (people) in the scans (people_tracker.hpp); people() gives
  /// them to the safety supervisor, which keeps every command out of where they will be.
  /// They are not obstacles for the reactive navigator: given their predicted paths as
  /// obstacles, it swerved to pass in front of people (tried: 60-80 % success instead of
  /// 100 % on a crossing person); waiting behind the crossing line is what people expect.
  bool track_people = true;
  /// Get out of the way of someone whose walk reaches the robot even where it stands
  /// (person_yield.hpp), before navigating; with people about, retry a target blocked by
  /// them and count travel half. Off by default: on the people suite it did not pay
  /// (docs/FIGURES.md, "Giving way"); it wants the governor's escape_people and
  /// people_slow_zone_m too (clickgo-bench --give-way sets all three).
  bool give_way = false;
  tracking::TrackerConfig tracking;
};

class Controller {
 public:
  /// Throws core::ConfigError (file + key) for a bad navigator configuration.
  Controller(const agent::Clock& clock, core::RobotConfig robot, ControllerConfig config);
  ~Controller();
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  // ----- sensor input (from the driver) -----
  void onOdometry(const agent::OdometrySample& odom);
  void onScan(const agent::LidarScan& scan);
  /// Remembers the frame (id, stamp, joints) so clicks on it can be projected with the
  /// pose at its capture time (pose history).
  void onFrame(const agent::CameraFrame& frame);
  /// True when the next frame given to onFrame should carry its image (a goal refinement is
  /// due); a driver that renders on demand (the simulator) renders only then.
  bool wantsFrameImage() const;

  // ----- operator input -----
  /// Projects and checks the click; on success starts navigating at once (the next tick()
  /// call, made by the caller right away, gives the first command).
  GoalResult submitClick(const ClickGoal& goal);
  /// A goal already on the floor (odometry frame), for tests and tools.
  GoalResult submitGoalOdom(std::uint64_t goal_id, const core::Pose2D& goal_odom,
                            bool keep_heading);
  void cancel();                            ///< -> cancelled, robot stopped
  void suspend(const std::string& reason);  ///< -> suspended (link loss), robot stopped
  void resume();                            ///< suspended -> navigating

  // ----- periodic -----
  /// One control cycle: localize, navigate. Returns the command to send (zero when idle,
  /// stopped or in error). Never throws.
  VelocityCommand tick();

  // ----- state for display and logs -----
  NavStatusInfo status() const;
  std::vector<core::Pose2D> plannedPath() const;             ///< odometry frame; empty if none
  core::Pose2D pose() const;                                 ///< corrected odometry pose, now
  std::optional<core::Pose2D> poseAt(double stamp_s) const;  ///< from the pose history
  /// The people being tracked and moving, in the base frame now (empty when nobody moves
  /// or tracking is off).
  std::vector<tracking::PeopleTracker::Predicted> people() const;
  /// Called on every state change (same thread as the call that caused it).
  void setStateCallback(std::function<void(const NavStatusInfo&)> callback);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clickgo::nav
