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
  double max_dt_s = 0.1;  ///< longer gaps between calls count as this for slewing
};

/// @brief Builds a GovernorConfig from a robot file (limits), other fields default.
GovernorConfig governorConfigFor(const core::RobotConfig& robot);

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
  double last_v_mps_ = 0.0;
  double last_w_radps_ = 0.0;
  std::optional<double> last_time_s_;
};

}  // namespace clickgo::safety
