#include "clickgo/nav/person_yield.hpp"

#include <algorithm>
#include <cmath>

namespace clickgo::nav {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// People slower than this are not a sweep (someone standing: the governor and the
/// navigator keep off them as off anything else).
constexpr double kMovingSpeed_mps = 0.1;

double wrap(double a) {
  return std::atan2(std::sin(a), std::cos(a));
}

/// Distance from a point to a polygon's outline, 0 inside it.
double distanceToPolygon(const core::Polygon2D& polygon, const Eigen::Vector2d& p) {
  if (polygon.empty() || core::pointInPolygon(polygon, p))
    return 0.0;
  double best = kInf;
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

double toward(double value, double target, double max_step) {
  return value + std::clamp(target - value, -max_step, max_step);
}

bool isMoving(const YieldPerson& p) {
  return p.velocity_mps.norm() >= kMovingSpeed_mps;
}

}  // namespace

PersonYield::PersonYield(core::Polygon2D footprint_m, YieldLimits limits, YieldConfig config)
    : footprint_m_(std::move(footprint_m)), limits_(limits), config_(std::move(config)) {
  for (const auto& p : footprint_m_) {
    radius_m_ = std::max(radius_m_, p.norm());
    half_width_m_ = std::max(half_width_m_, std::abs(p.y()));
    front_m_ = std::max(front_m_, p.x());
    rear_m_ = std::max(rear_m_, -p.x());
  }
  config_.step_s = std::max(config_.step_s, 0.02);
  config_.direction_step_rad = std::clamp(config_.direction_step_rad, 0.05, 1.6);
  if (limits_.max_turn_accel_radps2 <= 0.0)
    limits_.max_turn_accel_radps2 = 2.0 * limits_.max_turn_rate_radps;
}

void PersonYield::reset() {
  active_ = false;
  chosen_.reset();
}

double PersonYield::clearanceAt(const core::Pose2D& pose, const std::vector<YieldPerson>& people,
                                double t_s) const {
  const core::Pose2D inv = core::inverse(pose);
  double best = kInf;
  for (const YieldPerson& p : people) {
    const Eigen::Vector2d c = core::transformPoint(inv, p.position_m + p.velocity_mps * t_s);
    best = std::min(best, distanceToPolygon(footprint_m_, c) - p.radius_m);
  }
  return best;
}

double PersonYield::standingHitTime(const std::vector<YieldPerson>& people,
                                    double horizon_s) const {
  if (horizon_s < 0.0)
    horizon_s = config_.horizon_s;
  std::vector<YieldPerson> moving;
  for (const YieldPerson& p : people) {
    if (isMoving(p))
      moving.push_back(p);
  }
  if (moving.empty())
    return kInf;
  for (double t = 0.0; t <= horizon_s + 1e-9; t += config_.step_s) {
    if (clearanceAt(core::Pose2D{}, moving, t) < config_.margin_m)
      return t;
  }
  return kInf;
}

bool PersonYield::runIsFree(const Escape& e, const std::vector<Eigen::Vector2d>& obstacles) const {
  const double heading = e.reverse ? wrap(e.direction_rad + core::kPi) : wrap(e.direction_rad);
  // 1. The turn in place onto the heading: the footprint at every few degrees.
  const int n = static_cast<int>(std::ceil(std::abs(heading) / core::degToRad(5.0)));
  const double reach = radius_m_ + config_.static_margin_m;
  for (const Eigen::Vector2d& q : obstacles) {
    if (q.norm() > reach)
      continue;
    if (distanceToPolygon(footprint_m_, q) <= 0.0)
      continue;  // inside the footprint now: the robot itself, or noise
    for (int i = 1; i <= n; ++i) {
      const double yaw = heading * i / n;
      const Eigen::Vector2d local(std::cos(yaw) * q.x() + std::sin(yaw) * q.y(),
                                  -std::sin(yaw) * q.x() + std::cos(yaw) * q.y());
      if (distanceToPolygon(footprint_m_, local) < config_.static_margin_m)
        return false;
    }
  }
  // 2. The straight run along the heading (the footprint's box swept over the length).
  const double c = std::cos(heading), s = std::sin(heading);
  const double half = half_width_m_ + config_.static_margin_m;
  for (const Eigen::Vector2d& q : obstacles) {
    const double along = c * q.x() + s * q.y();
    const double across = -s * q.x() + c * q.y();
    if (std::abs(across) >= half)
      continue;
    if (!e.reverse && along > front_m_ && along < front_m_ + e.length_m + config_.static_margin_m)
      return false;
    if (e.reverse && along < -rear_m_ && along > -rear_m_ - e.length_m - config_.static_margin_m)
      return false;
  }
  return true;
}

void PersonYield::commandFor(const Escape& e, const core::Pose2D& at, double travelled_m,
                             double& v_out, double& w_out) const {
  const double heading = e.reverse ? e.direction_rad + core::kPi : e.direction_rad;
  const double err = wrap(heading - at.yaw_rad);
  const double alpha = limits_.max_turn_accel_radps2;
  const double w_cap =
      std::min(limits_.max_turn_rate_radps, std::sqrt(2.0 * alpha * std::abs(err)));
  const double left = std::max(0.0, e.length_m - travelled_m);
  if (std::abs(err) > config_.turn_first_rad) {
    v_out = 0.0;
    w_out = std::copysign(w_cap, err);
    return;
  }
  double speed =
      left > 0.01 ? std::min(limits_.max_speed_mps, std::sqrt(2.0 * limits_.max_accel_mps2 * left))
                  : 0.0;
  // Drive slower while still turning onto the heading.
  speed *= std::max(0.0, std::cos(err));
  v_out = e.reverse ? -speed : speed;
  w_out = std::clamp(3.0 * err, -w_cap, w_cap);
}

EscapeOutcome PersonYield::evaluate(const Escape& e, const std::vector<YieldPerson>& people,
                                    const std::vector<Eigen::Vector2d>& obstacles, double v_mps,
                                    double w_radps, const Eigen::Vector2d& goal_base) const {
  EscapeOutcome out;
  out.possible = runIsFree(e, obstacles);
  out.first_violation_s = kInf;
  const double dt = config_.step_s;
  const double now_clear = clearanceAt(core::Pose2D{}, people, 0.0);
  // Already closer than the margin: clear means never closer than now.
  const double need = std::min(config_.margin_m, now_clear - 0.02);
  core::Pose2D pose;
  double v = std::isfinite(v_mps) ? v_mps : 0.0, w = std::isfinite(w_radps) ? w_radps : 0.0;
  double travelled = 0.0;
  out.min_clearance_m = now_clear;
  for (double t = dt; t <= config_.horizon_s + 1e-9; t += dt) {
    double vc = 0.0, wc = 0.0;
    commandFor(e, pose, travelled, vc, wc);
    const double v_next = toward(v, vc, limits_.max_accel_mps2 * dt);
    const double w_next = toward(w, wc, limits_.max_turn_accel_radps2 * dt);
    const double vm = 0.5 * (v + v_next), wm = 0.5 * (w + w_next);
    const double mid_yaw = pose.yaw_rad + 0.5 * wm * dt;
    pose.x_m += vm * dt * std::cos(mid_yaw);
    pose.y_m += vm * dt * std::sin(mid_yaw);
    pose.yaw_rad = wrap(pose.yaw_rad + wm * dt);
    travelled += std::abs(vm) * dt;
    v = v_next;
    w = w_next;
    const double c = clearanceAt(pose, people, t);
    out.min_clearance_m = std::min(out.min_clearance_m, c);
    if (c < need && !std::isfinite(out.first_violation_s))
      out.first_violation_s = t;
  }
  out.driven_m = travelled;
  out.progress_m = goal_base.norm() - (goal_base - Eigen::Vector2d(pose.x_m, pose.y_m)).norm();
  return out;
}

YieldCommand PersonYield::update(const core::Pose2D& pose_odom,
                                 const std::vector<YieldPerson>& people_in,
                                 const std::vector<Eigen::Vector2d>& obstacles, double v_mps,
                                 double w_radps, const Eigen::Vector2d& goal_base) {
  YieldCommand out;
  std::vector<YieldPerson> people;
  for (const YieldPerson& p : people_in) {
    if (p.position_m.allFinite() && p.velocity_mps.allFinite() && std::isfinite(p.radius_m))
      people.push_back(p);
  }
  const double horizon = config_.horizon_s + (active_ ? config_.end_extra_s : 0.0);
  if (people.empty() || !std::isfinite(standingHitTime(people, horizon))) {
    reset();
    return out;
  }
  active_ = true;
  out.active = true;
  const Eigen::Vector2d goal = goal_base.allFinite() ? goal_base : Eigen::Vector2d::Zero();

  // The escape being followed, if it is still clear (its direction is kept in the odometry
  // frame, its length counts from where it was chosen).
  std::optional<Escape> pick;
  EscapeOutcome pick_outcome;
  std::optional<Escape> kept;  // the one followed, when no longer clear
  EscapeOutcome kept_outcome;
  if (chosen_) {
    Escape e = *chosen_;
    e.direction_rad = wrap(chosen_->direction_rad - pose_odom.yaw_rad);
    const double moved =
        std::hypot(pose_odom.x_m - chosen_from_.x_m, pose_odom.y_m - chosen_from_.y_m);
    e.length_m = std::max(0.0, chosen_->length_m - moved);
    const EscapeOutcome o = evaluate(e, people, obstacles, v_mps, w_radps, goal);
    if (o.possible && !std::isfinite(o.first_violation_s)) {
      pick = e;
      pick_outcome = o;
    } else if (o.possible) {
      kept = e;
      kept_outcome = o;
    }
  }
  if (!pick) {
    double best_cost = kInf;
    bool best_clear = false;
    const int n = static_cast<int>(std::round(2.0 * core::kPi / config_.direction_step_rad));
    for (int k = 0; k < n; ++k) {
      const double dir = wrap(k * 2.0 * core::kPi / n);
      for (const bool reverse : {false, true}) {
        for (const double len : config_.lengths_m) {
          const Escape e{dir, reverse, len};
          const EscapeOutcome o = evaluate(e, people, obstacles, v_mps, w_radps, goal);
          if (!o.possible)
            continue;
          const bool clear = !std::isfinite(o.first_violation_s);
          const double turn = std::abs(wrap(reverse ? dir + core::kPi : dir));
          double cost;
          if (clear) {
            cost = -2.0 * std::min(o.min_clearance_m, config_.comfort_m) - 0.5 * o.progress_m +
                   0.3 * o.driven_m + 0.1 * turn;
          } else {
            cost = 100.0 - 10.0 * o.first_violation_s - std::min(o.min_clearance_m, 0.5);
          }
          if ((clear && !best_clear) || (clear == best_clear && cost < best_cost)) {
            best_cost = cost;
            best_clear = clear;
            pick = e;
            pick_outcome = o;
          }
        }
      }
    }
    // Nothing clear: keep to the escape being followed unless another one meets the people
    // clearly later (switching back and forth helps nobody).
    if (kept &&
        (!pick || (!best_clear && kept_outcome.first_violation_s >=
                                      pick_outcome.first_violation_s - config_.switch_gain_s))) {
      pick = kept;
      pick_outcome = kept_outcome;
    } else if (pick) {
      chosen_ =
          Escape{wrap(pick->direction_rad + pose_odom.yaw_rad), pick->reverse, pick->length_m};
      chosen_from_ = pose_odom;
    } else {
      chosen_.reset();
    }
  }
  if (!pick)
    return out;  // nowhere to go: stand still
  out.escape = *pick;
  out.clear = !std::isfinite(pick_outcome.first_violation_s);
  if (!out.clear && !kept) {
    // No way out that keeps clear, and none being followed: standing still, the robot is at
    // least not what moves into anyone.
    chosen_.reset();
    return out;
  }
  commandFor(*pick, core::Pose2D{}, 0.0, out.v_mps, out.w_radps);  // its length counts from here
  return out;
}

}  // namespace clickgo::nav
