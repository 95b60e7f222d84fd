#include "clickgo/nav/final_approach.hpp"

#include <algorithm>
#include <cmath>

namespace clickgo::nav {

namespace {

double distanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

/// Speed allowed to stop within `distance` at deceleration `decel`.
double stoppingSpeed(double distance, double decel) {
  return distance > 0.0 ? std::sqrt(2.0 * decel * distance) : 0.0;
}

}  // namespace

bool pointInInflatedPolygon(const core::Polygon2D& polygon, const Eigen::Vector2d& point,
                            double margin_m) {
  const std::size_t n = polygon.size();
  if (n < 3)
    return false;
  if (core::pointInPolygon(polygon, point))
    return true;
  if (margin_m <= 0.0)
    return false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    if (distanceToSegment(point, polygon[j], polygon[i]) <= margin_m)
      return true;
  }
  return false;
}

bool approachIsClear(const core::Pose2D& pose, const core::Pose2D& goal,
                     const core::Polygon2D& footprint_m,
                     const std::vector<Eigen::Vector2d>& obstacles_base, double margin_m,
                     double turn_first_rad) {
  // Goal in the base frame.
  const core::Pose2D rel = core::compose(core::inverse(pose), goal);
  const double d = std::hypot(rel.x_m, rel.y_m);
  const double bearing = d > 1e-6 ? std::atan2(rel.y_m, rel.x_m) : 0.0;
  // Sample footprint poses (base frame) along the maneuver.
  std::vector<core::Pose2D> poses;
  double drive_yaw = 0.0;
  if (std::abs(bearing) > turn_first_rad) {
    const int n = static_cast<int>(std::ceil(std::abs(bearing) / 0.1)) + 1;
    for (int i = 0; i <= n; ++i)
      poses.push_back({0.0, 0.0, bearing * i / n});
    drive_yaw = bearing;
  } else {
    drive_yaw = bearing;  // the arc is close to the chord at these bearings
  }
  const int steps = static_cast<int>(std::ceil(d / 0.05)) + 1;
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    const double yaw = std::abs(bearing) > turn_first_rad ? drive_yaw : bearing * t;
    poses.push_back({rel.x_m * t, rel.y_m * t, yaw});
  }
  const double final_turn = core::wrapAngle(rel.yaw_rad - drive_yaw);
  const int nt = static_cast<int>(std::ceil(std::abs(final_turn) / 0.1)) + 1;
  for (int i = 0; i <= nt; ++i) {
    poses.push_back({rel.x_m, rel.y_m, drive_yaw + final_turn * i / nt});
  }
  // Obstacle points are moved into each sampled footprint's frame: invert the poses once.
  for (auto& p : poses)
    p = core::inverse(p);
  // Radius of the footprint for a cheap pre-filter.
  double radius = 0.0;
  for (const auto& v : footprint_m)
    radius = std::max(radius, v.norm());
  radius += margin_m;
  for (const auto& pt : obstacles_base) {
    // Skip points far from the whole maneuver.
    if (distanceToSegment(pt, {0.0, 0.0}, {rel.x_m, rel.y_m}) > radius)
      continue;
    for (const auto& footprint_T_base : poses) {
      const Eigen::Vector2d local = core::transformPoint(footprint_T_base, pt);
      if (local.norm() > radius)
        continue;
      if (pointInInflatedPolygon(footprint_m, local, margin_m))
        return false;
    }
  }
  return true;
}

FinalApproach::FinalApproach(ApproachLimits limits) : limits_(limits) {}

ApproachCommand FinalApproach::step(const core::Pose2D& pose, double v_mps, double w_radps,
                                    const core::Pose2D& goal, double dt_s) {
  ApproachCommand out;
  const ApproachLimits& L = limits_;
  const double decel = L.decel_ratio * L.max_accel_mps2;
  const double dt = std::clamp(dt_s, 0.0, 0.2);
  if (phase_ == ApproachPhase::driving) {
    const core::Pose2D rel = core::compose(core::inverse(pose), goal);
    const double d = std::hypot(rel.x_m, rel.y_m);
    const double bearing = std::atan2(rel.y_m, rel.x_m);
    if (d < L.near_m) {
      // Along-track only: no steering singularity next to the point.
      const double along = rel.x_m;
      if (std::abs(along) <= L.position_tolerance_m) {
        phase_ = ApproachPhase::aligning;
      } else {
        const double lead = std::abs(v_mps) * dt;
        const double speed =
            std::min(L.max_speed_mps, stoppingSpeed(std::abs(along) - lead, decel));
        out.v_mps = std::copysign(std::max(speed, 0.015), along);
        out.phase = phase_;
        return out;
      }
    } else if (std::abs(bearing) > L.turn_first_rad && std::abs(v_mps) < 0.05) {
      // Face the goal first.
      const double lead = std::abs(w_radps) * dt;
      const double w = std::min(L.max_turn_rate_radps,
                                stoppingSpeed(std::abs(bearing) - lead, L.angular_decel_radps2));
      out.w_radps = std::copysign(std::max(w, 0.05), bearing);
      out.phase = phase_;
      return out;
    } else {
      const double lead = std::abs(v_mps) * dt;
      double v = std::min(L.max_speed_mps, stoppingSpeed(d - lead, decel));
      v = std::max(v, 0.02) * std::max(std::cos(bearing), 0.0);
      // Pure pursuit on the goal point: curvature 2 sin(b) / d.
      double w = v * 2.0 * std::sin(bearing) / d;
      if (std::abs(w) > L.max_turn_rate_radps) {
        v *= L.max_turn_rate_radps / std::abs(w);
        w = std::copysign(L.max_turn_rate_radps, w);
      }
      out.v_mps = v;
      out.w_radps = w;
      out.phase = phase_;
      return out;
    }
  }
  if (phase_ == ApproachPhase::aligning) {
    const double err = core::wrapAngle(goal.yaw_rad - pose.yaw_rad);
    if (std::abs(err) <= L.heading_tolerance_rad) {
      phase_ = ApproachPhase::done;
    } else {
      const double lead = std::abs(w_radps) * dt;
      const double w = std::min(L.max_turn_rate_radps,
                                stoppingSpeed(std::abs(err) - lead, L.angular_decel_radps2));
      out.w_radps = std::copysign(std::max(w, 0.03), err);
      out.phase = phase_;
      return out;
    }
  }
  out.phase = phase_;
  return out;
}

}  // namespace clickgo::nav
