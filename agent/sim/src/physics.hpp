#pragma once
/// @file physics.hpp
/// @brief Internal: differential-drive kinematics with speed and acceleration limits, and
/// the wheel odometry error model.

#include "clickgo/core/types.hpp"

namespace clickgo::sim::detail {

/// @brief Limits of the true base. The angular acceleration limit is derived from the
/// linear one: max_accel_mps2 / kWheelLever_m (a wheel 0.25 m from the centre).
struct DriveLimits {
  double max_speed_mps = 0.4;
  double max_turn_rate_radps = 1.5;
  double max_accel_mps2 = 0.5;
  double max_ang_accel_radps2 = 2.0;
};
constexpr double kWheelLever_m = 0.25;

/// @brief Moves `current` toward the command, clamped to the speed limits, by at most the
/// acceleration limit times dt_s.
double rampToward(double current, double target, double max_abs, double max_rate, double dt_s);

/// @brief Exact arc integration of constant (v, w) over dt_s.
core::Pose2D integrateArc(const core::Pose2D& p, double v_mps, double w_radps, double dt_s);

/// @brief Exact arc for a distance and a heading change (odometry increments).
core::Pose2D applyIncrement(const core::Pose2D& p, double ds_m, double dyaw_rad);

}  // namespace clickgo::sim::detail
