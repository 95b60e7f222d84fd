#pragma once
/// @file velocity_governor.hpp
/// @brief Limits every velocity command (joystick or navigation) to the robot file's speed,
/// turn rate and acceleration, and slows then stops the robot in front of obstacles seen by
/// the latest lidar scan, sweeping the footprint along the commanded arc.

#include <optional>
#include <string>
#include <vector>

#include "clickgo/agent/robot_driver.hpp"
#include "clickgo/core/robot_config.hpp"
#include "clickgo/core/types.hpp"

namespace clickgo::safety {

/// @brief Tuning of the governor. Limits default to the robot file's values.
struct GovernorConfig {
  double max_speed_mps = 0.4;
  double max_turn_rate_radps = core::degToRad(90.0);
  double max_accel_mps2 = 0.5;         ///< also the braking deceleration assumed for stopping
  double max_turn_accel_radps2 = 0.0;  ///< 0 = 2 x max_turn_rate per second
  double stop_margin_m = 0.05;         ///< clearance kept between footprint and obstacle
  double slow_zone_m = 0.5;            ///< speed scales down linearly over this free distance
  double min_speed_mps = 0.03;         ///< a cap below this is a stop
  double turn_check_rad = core::degToRad(20.0);  ///< in-place rotation checked this far ahead
  double step_m = 0.02;                          ///< sweep resolution along the path
  double max_dt_s = 0.1;          ///< longer gaps between calls count as this for slewing
  double people_horizon_s = 1.5;  ///< how far ahead the robot keeps out of people's way
  double people_margin_m = 0.1;   ///< kept between the footprint and a person, meanwhile
  double back_off_mps = 0.15;     ///< backing off from a person heading into the robot
  /// escape_people: when standing still is in a person's way too, a command that meets them
  /// no sooner than
  /// escape_gain_s after standing would, and no sooner than the robot can brake to rest plus
  /// escape_reserve_s, is kept (it gets the robot out of their way; a later cycle stops it in
  /// time if the person comes anyway).
  bool escape_people = false;  ///< off: standing still or backing off only
  double escape_gain_s = 0.2;
  /// Toward a person who stands (slower than people_still_mps: stopped, or turning round)
  /// closer than people_margin_m + people_slow_zone_m, the speed drops linearly to
  /// people_slow_mps (the robot can stop at once if they step toward it).
  double people_slow_zone_m = 0.0;  ///< 0: off
  double people_slow_mps = 0.15;
  double people_still_mps = 0.3;
  double escape_reserve_s = 0.6;
};

/// @brief Builds a GovernorConfig from a robot file (limits), other fields default.
GovernorConfig governorConfigFor(const core::RobotConfig& robot);

/// @brief A person (or any moving obstacle) as the tracker predicts it, in the base frame.
struct MovingDisc {
  Eigen::Vector2d position_m{0.0, 0.0};
  Eigen::Vector2d velocity_mps{0.0, 0.0};
  double radius_m = 0.25;
};

/// @brief Why the governor changed a command.
enum class Limit {
  none,       ///< passed unchanged
  invalid,    ///< non-finite input: zero
  speed,      ///< clamped to max speed or turn rate
  accel,      ///< slewed by the acceleration limit
  slow_zone,  ///< scaled down in front of an obstacle
  obstacle,   ///< stopped in front of an obstacle (translation and/or rotation)
};
/// @brief "none", "invalid", "speed", "accel", "slow_zone", "obstacle".
const char* limitName(Limit l);

struct GovernedCommand {
  double v_mps = 0.0;
  double w_radps = 0.0;
  Limit limit = Limit::none;     ///< the strongest limit applied
  double free_distance_m = 0.0;  ///< free travel along the arc (inf when nothing in reach)
  bool yielding = false;         ///< changed to keep out of a person's way
};

/// @brief The velocity governor. Not thread-safe; call from the control thread.
class VelocityGovernor {
 public:
  VelocityGovernor(core::Polygon2D footprint_m, GovernorConfig config);

  /// @brief Stores the obstacle points of a scan (base frame). Returns with no return,
  /// NaN, <= 0 or >= range_max are skipped.
  void setScan(const agent::LidarScan& scan);
  /// @brief Obstacle points directly in the base frame (tests, tools).
  void setObstaclePoints(std::vector<Eigen::Vector2d> points_m);
  /// @brief The people being tracked (base frame now: position, velocity, radius). Each
  /// command is checked against where they will be over people_horizon_s: the robot
  /// following the command must keep people_margin_m from every person at every moment.
  /// The fastest of the command, 3/4, 1/2 and 1/4 of it, or a stop, that does is taken;
  /// when even standing still would be in a person's way, the command itself if it gets out
  /// of their way (with escape_people: it meets them escape_gain_s later than standing, and
  /// later than braking to rest plus escape_reserve_s), else backing off slowly if that
  /// keeps clear all the way (and the lidar sees the way behind free), else standing still:
  /// the robot is never what moves into a person it could have kept clear of. With someone
  /// within people_margin_m already (against the robot), it holds still until they step
  /// away. Replaces the last set.
  void setPeople(std::vector<MovingDisc> people);
  void clearObstacles();

  /// @brief Governs one command at time now_s (the injected clock). Never throws.
  GovernedCommand govern(double v_mps, double w_radps, double now_s);
  /// @brief Forgets the last output (the robot is known to be stopped), so the next
  /// command accelerates from zero.
  void reset();

  /// @brief Free distance the footprint can travel along the arc of (v, w) before touching
  /// an obstacle point (infinity if none within look_ahead_m). Points already inside the
  /// footprint are ignored (self returns).
  double freeDistance(double v_mps, double w_radps, double look_ahead_m) const;
  /// @brief When (seconds from now) following (v, w) first comes within people_margin_m of a
  /// person, within people_horizon_s; infinity if never.
  /// horizon_s < 0: people_horizon_s.
  double personHitTime(double v_mps, double w_radps, double horizon_s = -1.0) const;
  /// @brief True if rotating in place by up to angle_rad (signed) makes the footprint hit.
  bool rotationBlocked(double angle_rad) const;

  const GovernorConfig& config() const { return config_; }
  double lastV() const { return last_v_mps_; }
  double lastW() const { return last_w_radps_; }

 private:
  bool hitsAt(const core::Pose2D& pose, const std::vector<Eigen::Vector2d>& pts) const;

  core::Polygon2D footprint_m_;
  double footprint_radius_m_ = 0.0;
  GovernorConfig config_;
  std::vector<Eigen::Vector2d> points_m_;  ///< outside the footprint
  std::vector<MovingDisc> people_;
  double last_v_mps_ = 0.0;
  double last_w_radps_ = 0.0;
  std::optional<double> last_time_s_;
};

}  // namespace clickgo::safety
