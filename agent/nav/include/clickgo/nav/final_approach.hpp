#pragma once
/// @file final_approach.hpp
/// @brief The last metre: drive straight to the goal point at speed with a smooth
/// deceleration, stop about a centimetre from it, then turn in place to the final heading.

#include <vector>

#include "clickgo/core/types.hpp"

namespace clickgo::nav {

/// @brief Limits and tolerances of the final approach.
struct ApproachLimits {
  double max_speed_mps = 0.4;
  double max_turn_rate_radps = 1.5;
  double max_accel_mps2 = 0.5;
  double decel_ratio = 0.8;             ///< plan deceleration at this share of max_accel
  double angular_decel_radps2 = 2.0;    ///< planned angular deceleration
  double position_tolerance_m = 0.004;  ///< stop driving this close (along the heading)
  double heading_tolerance_rad = 0.004;
  double turn_first_rad = 0.6;  ///< bearing above which it turns in place first
  double near_m = 0.04;         ///< closer than this: no more steering, along-track only
};

/// @brief Phase of the final approach.
enum class ApproachPhase { driving, aligning, done };

struct ApproachCommand {
  double v_mps = 0.0;
  double w_radps = 0.0;
  ApproachPhase phase = ApproachPhase::driving;
};

/// @brief True when the final approach maneuver (turn to face the goal if needed, straight
/// drive, turn to the final heading) keeps the footprint inflated by margin_m clear of
/// every obstacle point (points in the robot base frame at `pose`).
bool approachIsClear(const core::Pose2D& pose, const core::Pose2D& goal,
                     const core::Polygon2D& footprint_m,
                     const std::vector<Eigen::Vector2d>& obstacles_base, double margin_m,
                     double turn_first_rad = 0.6);

/// @brief True when the point lies inside the polygon grown by margin_m.
bool pointInInflatedPolygon(const core::Polygon2D& polygon, const Eigen::Vector2d& point,
                            double margin_m);

/// @brief The final-approach control law (stateless but for the phase).
class FinalApproach {
 public:
  explicit FinalApproach(ApproachLimits limits = {});
  void reset() { phase_ = ApproachPhase::driving; }
  ApproachPhase phase() const { return phase_; }
  const ApproachLimits& limits() const { return limits_; }
  /// @param pose current pose, @param v_mps current speed, @param dt_s control period,
  /// @param goal goal pose (same frame)
  ApproachCommand step(const core::Pose2D& pose, double v_mps, double w_radps,
                       const core::Pose2D& goal, double dt_s);

 private:
  ApproachLimits limits_;
  ApproachPhase phase_ = ApproachPhase::driving;
};

}  // namespace clickgo::nav
