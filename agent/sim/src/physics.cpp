/// @file physics.cpp
/// @brief Differential-drive integration (exact arcs) and the velocity ramp.

#include "physics.hpp"

#include <algorithm>
#include <cmath>

namespace clickgo::sim::detail {

double rampToward(double current, double target, double max_abs, double max_rate, double dt_s) {
  const double goal = std::clamp(target, -max_abs, max_abs);
  const double step = max_rate * dt_s;
  return current + std::clamp(goal - current, -step, step);
}

core::Pose2D applyIncrement(const core::Pose2D& p, double ds_m, double dyaw_rad) {
  core::Pose2D out = p;
  // Chord of the arc: length 2 r sin(dyaw/2) = ds sinc(dyaw/2), at heading yaw + dyaw/2.
  const double half = 0.5 * dyaw_rad;
  const double chord = std::abs(half) < 1e-9 ? ds_m : ds_m * std::sin(half) / half;
  out.x_m += chord * std::cos(p.yaw_rad + half);
  out.y_m += chord * std::sin(p.yaw_rad + half);
  out.yaw_rad = core::wrapAngle(p.yaw_rad + dyaw_rad);
  return out;
}

core::Pose2D integrateArc(const core::Pose2D& p, double v_mps, double w_radps, double dt_s) {
  return applyIncrement(p, v_mps * dt_s, w_radps * dt_s);
}

}  // namespace clickgo::sim::detail
