#include "clickgo/safety/velocity_governor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace clickgo::safety {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Pose after moving for time t at constant (v, w) from the origin.
core::Pose2D arcPose(double v_mps, double w_radps, double t_s) {
  core::Pose2D p;
  const double th = w_radps * t_s;
  if (std::abs(w_radps) < 1e-9) {
    p.x_m = v_mps * t_s;
  } else {
    p.x_m = v_mps / w_radps * std::sin(th);
    p.y_m = v_mps / w_radps * (1.0 - std::cos(th));
  }
  p.yaw_rad = th;
  return p;
}

double slew(double target, double last, double max_delta) {
  // Braking (towards zero, same sign or crossing) is immediate up to zero; speeding up is
  // limited to max_delta from the last output.
  if (target * last < 0.0) {
    last = 0.0;  // reversing: stop first (immediate), then accelerate the other way
  }
  if (std::abs(target) <= std::abs(last)) {
    return target;
  }
  const double step = std::clamp(target - last, -max_delta, max_delta);
  return last + step;
}

}  // namespace

const char* limitName(Limit l) {
  switch (l) {
    case Limit::none:
      return "none";
    case Limit::invalid:
      return "invalid";
    case Limit::speed:
      return "speed";
    case Limit::accel:
      return "accel";
    case Limit::slow_zone:
      return "slow_zone";
    case Limit::obstacle:
      return "obstacle";
  }
  return "none";
}

GovernorConfig governorConfigFor(const core::RobotConfig& robot) {
  GovernorConfig c;
  c.max_speed_mps = robot.max_speed_mps;
  c.max_turn_rate_radps = core::degToRad(robot.max_turn_rate_dps);
  c.max_accel_mps2 = robot.max_accel_mps2;
  return c;
}

VelocityGovernor::VelocityGovernor(core::Polygon2D footprint_m, GovernorConfig config)
    : footprint_m_(std::move(footprint_m)), config_(config) {
  if (config_.max_turn_accel_radps2 <= 0.0) {
    config_.max_turn_accel_radps2 = 2.0 * config_.max_turn_rate_radps;
  }
  for (const auto& p : footprint_m_) {
    footprint_radius_m_ = std::max(footprint_radius_m_, p.norm());
  }
}

namespace {

/// Finite points outside the footprint (the rest are the robot itself, or garbage).
std::vector<Eigen::Vector2d> outside(const core::Polygon2D& footprint_m,
                                     const std::vector<Eigen::Vector2d>& points_m) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(points_m.size());
  for (const auto& p : points_m) {
    if (p.allFinite() && !core::pointInPolygon(footprint_m, p)) {
      out.push_back(p);
    }
  }
  return out;
}

/// Distance from a point to a polygon's outline, 0 inside it.
double distanceToPolygon(const core::Polygon2D& polygon, const Eigen::Vector2d& p) {
  if (polygon.empty() || core::pointInPolygon(polygon, p)) {
    return 0.0;
  }
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double u = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + u * ab - p).norm());
  }
  return best;
}

}  // namespace

void VelocityGovernor::setObstaclePoints(std::vector<Eigen::Vector2d> points_m) {
  points_m_ = outside(footprint_m_, points_m);
}

void VelocityGovernor::setPeople(std::vector<MovingDisc> people) {
  people_.clear();
  for (const MovingDisc& d : people) {
    if (d.position_m.allFinite() && d.velocity_mps.allFinite() && std::isfinite(d.radius_m) &&
        d.radius_m >= 0.0) {
      people_.push_back(d);
    }
  }
}

void VelocityGovernor::setScan(const agent::LidarScan& scan) {
  setObstaclePoints(agent::scanPointsInBase(scan));
}

void VelocityGovernor::clearObstacles() {
  points_m_.clear();
  people_.clear();
}

void VelocityGovernor::reset() {
  last_v_mps_ = 0.0;
  last_w_radps_ = 0.0;
  last_time_s_.reset();
}

bool VelocityGovernor::hitsAt(const core::Pose2D& pose,
                              const std::vector<Eigen::Vector2d>& pts) const {
  const core::Pose2D inv = core::inverse(pose);
  for (const auto& q : pts) {
    if (core::pointInPolygon(footprint_m_, core::transformPoint(inv, q))) {
      return true;
    }
  }
  return false;
}

double VelocityGovernor::freeDistance(double v_mps, double w_radps, double look_ahead_m) const {
  if (std::abs(v_mps) < 1e-9 || points_m_.empty()) {
    return kInf;
  }
  // Only points the footprint can reach within the look-ahead matter.
  const double reach = look_ahead_m + footprint_radius_m_;
  std::vector<Eigen::Vector2d> near;
  for (const auto& q : points_m_) {
    if (q.norm() <= reach) {
      near.push_back(q);
    }
  }
  if (near.empty()) {
    return kInf;
  }
  const double speed = std::abs(v_mps);
  double step = config_.step_m;
  if (std::abs(w_radps) > 1e-9) {
    step = std::min(step, speed / std::abs(w_radps) * core::degToRad(3.0));
  }
  step = std::max(step, 1e-3);
  for (double d = step; d <= look_ahead_m + 1e-12; d += step) {
    if (hitsAt(arcPose(v_mps, w_radps, d / speed), near)) {
      return d - step;  // last free sample
    }
  }
  return kInf;
}

double VelocityGovernor::personHitTime(double v_mps, double w_radps, double horizon_s) const {
  constexpr double kStep_s = 0.05;
  if (horizon_s < 0.0)
    horizon_s = config_.people_horizon_s;
  for (double t = 0.0; t <= horizon_s + 1e-9; t += kStep_s) {
    const core::Pose2D inv = core::inverse(arcPose(v_mps, w_radps, t));
    for (const MovingDisc& d : people_) {
      const Eigen::Vector2d c = core::transformPoint(inv, d.position_m + d.velocity_mps * t);
      if (distanceToPolygon(footprint_m_, c) < d.radius_m + config_.people_margin_m) {
        return t;
      }
    }
  }
  return kInf;
}

bool VelocityGovernor::rotationBlocked(double angle_rad) const {
  if (points_m_.empty() || angle_rad == 0.0) {
    return false;
  }
  std::vector<Eigen::Vector2d> near;
  for (const auto& q : points_m_) {
    if (q.norm() <= footprint_radius_m_ + 1e-6) {
      near.push_back(q);
    }
  }
  if (near.empty()) {
    return false;
  }
  const double step = core::degToRad(1.0);
  const double n = std::ceil(std::abs(angle_rad) / step);
  for (int i = 1; i <= static_cast<int>(n); ++i) {
    core::Pose2D p;
    p.yaw_rad = angle_rad * i / n;
    if (hitsAt(p, near)) {
      return true;
    }
  }
  return false;
}

GovernedCommand VelocityGovernor::govern(double v_mps, double w_radps, double now_s) {
  GovernedCommand out;
  out.free_distance_m = kInf;
  double dt = config_.max_dt_s;
  if (last_time_s_ && std::isfinite(now_s)) {
    dt = std::clamp(now_s - *last_time_s_, 0.0, config_.max_dt_s);
  }
  if (std::isfinite(now_s)) {
    last_time_s_ = now_s;
  }
  if (!std::isfinite(v_mps) || !std::isfinite(w_radps)) {
    out.limit = Limit::invalid;
    last_v_mps_ = 0.0;
    last_w_radps_ = 0.0;
    return out;
  }
  Limit limit = Limit::none;
  auto raise = [&limit](Limit l) { limit = std::max(limit, l); };

  // 1. Robot limits.
  double v = std::clamp(v_mps, -config_.max_speed_mps, config_.max_speed_mps);
  double w = std::clamp(w_radps, -config_.max_turn_rate_radps, config_.max_turn_rate_radps);
  if (v != v_mps || w != w_radps) {
    raise(Limit::speed);
  }

  // 2. Obstacles along the arc (forward or behind, following the sign of v).
  if (std::abs(v) > 1e-9) {
    const double brake = std::max(config_.max_accel_mps2, 1e-3);
    const double look = config_.slow_zone_m + config_.stop_margin_m +
                        config_.max_speed_mps * config_.max_speed_mps / (2.0 * brake) + 0.05;
    const double free = freeDistance(v, w, look);
    out.free_distance_m = free;
    if (std::isfinite(free)) {
      const double room = free - config_.stop_margin_m;
      double cap =
          room <= 0.0 ? 0.0 : config_.max_speed_mps * std::min(1.0, room / config_.slow_zone_m);
      cap = std::min(cap, room <= 0.0 ? 0.0 : std::sqrt(2.0 * brake * room));
      if (cap < config_.min_speed_mps) {
        // Stopped: keep the turn only if rotating in place stays clear.
        v = 0.0;
        raise(Limit::obstacle);
      } else if (std::abs(v) > cap) {
        const double scale = cap / std::abs(v);
        v *= scale;
        w *= scale;  // keep the arc's curvature
        raise(Limit::slow_zone);
      }
    }
  }
  // 2a. Slowly toward people who stand (or turn round): they may step toward the robot at
  // any moment, and the robot must be able to stop before they meet.
  if (!people_.empty() && std::abs(v) > 1e-9 && config_.people_slow_zone_m > 0.0) {
    const Eigen::Vector2d heading(v > 0.0 ? 1.0 : -1.0, 0.0);
    double cap = config_.max_speed_mps;
    for (const MovingDisc& d : people_) {
      if (d.position_m.dot(heading) <= 0.0 || d.velocity_mps.norm() > config_.people_still_mps)
        continue;  // behind the way the robot goes, or walking (their sweep is checked below)
      const double gap = distanceToPolygon(footprint_m_, d.position_m) - d.radius_m;
      const double f =
          std::clamp((gap - config_.people_margin_m) / config_.people_slow_zone_m, 0.0, 1.0);
      cap = std::min(
          cap, config_.people_slow_mps + f * (config_.max_speed_mps - config_.people_slow_mps));
    }
    if (std::abs(v) > cap) {
      const double scale = cap / std::abs(v);
      v *= scale;
      w *= scale;
      raise(Limit::slow_zone);
    }
  }
  // 2b. People: keep out of where they will be (same curvature, slower, stopped, or back).
  // Someone against the robot already (within the margin now): hold still until they step
  // away; any move would be one into them, or one they follow into.
  if (!people_.empty() && personHitTime(0.0, 0.0, 0.0) == 0.0) {
    if (v != 0.0 || w != 0.0) {
      v = 0.0;
      w = 0.0;
      out.yielding = true;
      raise(Limit::obstacle);
    }
  } else if (!people_.empty() && !std::isfinite(personHitTime(v, w))) {
    // The command keeps clear.
  } else if (!people_.empty()) {
    const double curvature = std::abs(v) > 1e-9 ? w / v : 0.0;
    double best_v = 0.0, best_hit = -1.0;
    bool found = false;
    for (const double f : {0.75, 0.5, 0.25, 0.0}) {
      const double vc = v * f;
      const double hit = personHitTime(vc, std::abs(v) > 1e-9 ? curvature * vc : 0.0);
      if (!std::isfinite(hit)) {
        best_v = vc;
        found = true;
        break;
      }
      if (hit > best_hit) {
        best_hit = hit;
        best_v = vc;
      }
    }
    if (!found) {
      // Nothing keeps clear, not even standing still: someone walks at the robot. A command
      // that gets out of their way (it meets them clearly later than standing would, and
      // later than the robot needs to brake to rest) is kept: the next cycles stop the robot
      // in time if the person comes anyway. Else back off if that keeps clear all the way;
      // else stand still, so that the robot is not what moves into anyone.
      const double hit_cmd = personHitTime(v, w);
      const double hit_still = personHitTime(0.0, 0.0);
      const double brake_s = std::abs(v) / std::max(config_.max_accel_mps2, 1e-3);
      if (config_.escape_people && hit_cmd >= hit_still + config_.escape_gain_s &&
          hit_cmd >= brake_s + config_.escape_reserve_s) {
        best_v = v;
      } else {
        best_v = 0.0;
        const double back = -config_.back_off_mps;
        if (std::abs(v) > 1e-9 && !std::isfinite(personHitTime(back, 0.0)) &&
            freeDistance(back, 0.0, 0.3) > 0.3) {
          best_v = back;
        }
      }
    }
    if (best_v != v) {
      w = std::abs(v) > 1e-9 ? curvature * best_v : w;
      v = best_v;
      out.yielding = true;
      raise(v == 0.0 ? Limit::obstacle : Limit::slow_zone);
    }
  }
  if (std::abs(v) <= 1e-9 && std::abs(w) > 1e-9) {
    const double look =
        std::max(config_.turn_check_rad, w * w / (2.0 * config_.max_turn_accel_radps2));
    if (rotationBlocked(std::copysign(look, w))) {
      w = 0.0;
      raise(Limit::obstacle);
    }
  }

  // 3. Acceleration limits (braking is never delayed).
  const double v_slewed = slew(v, last_v_mps_, config_.max_accel_mps2 * dt);
  const double w_slewed = slew(w, last_w_radps_, config_.max_turn_accel_radps2 * dt);
  if (v_slewed != v || w_slewed != w) {
    raise(Limit::accel);
  }
  out.v_mps = v_slewed;
  out.w_radps = w_slewed;
  out.limit = limit;
  last_v_mps_ = out.v_mps;
  last_w_radps_ = out.w_radps;
  return out;
}

}  // namespace clickgo::safety
