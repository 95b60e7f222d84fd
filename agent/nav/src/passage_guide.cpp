#include "clickgo/nav/passage_guide.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "clickgo/nav/final_approach.hpp"

namespace clickgo::nav {

namespace {

double wrapAngle(double a) {
  return std::atan2(std::sin(a), std::cos(a));
}

Eigen::Vector2d xy(const core::Pose2D& p) {
  return {p.x_m, p.y_m};
}

std::string fmt(double v, int decimals = 2) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(decimals);
  const double scale = std::pow(10.0, decimals);
  const double rounded = std::round(v * scale) / scale;
  os << (rounded == 0.0 ? 0.0 : rounded);  // no "-0.00"
  return os.str();
}

std::string at(const Eigen::Vector2d& p) {
  return "(" + fmt(p.x()) + ", " + fmt(p.y()) + ")";
}

}  // namespace

PassageGuide::PassageGuide(const core::RobotConfig& robot, PassageGuideConfig config)
    : robot_(robot), config_(config) {
  half_width_m_ = 0.0;
  half_length_m_ = 0.0;
  radius_m_ = 0.0;
  for (const auto& v : robot_.footprint_m) {
    half_width_m_ = std::max(half_width_m_, std::abs(v.y()));
    half_length_m_ = std::max(half_length_m_, std::abs(v.x()));
    radius_m_ = std::max(radius_m_, v.norm());
  }
  plan_params_.robot_half_width_m = half_width_m_;
}

void PassageGuide::resetGrid(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d m(config_.grid_margin_m, config_.grid_margin_m);
  grid_.reset(a.cwiseMin(b) - m, a.cwiseMax(b) + m, config_.resolution_m);
}

void PassageGuide::start(const core::Pose2D& pose, const core::Pose2D& goal) {
  goal_ = goal;
  resetGrid(xy(pose), xy(goal));
  stage_ = Stage::free;
  path_.clear();
  passage_.reset();
  passed_.clear();
  need_plan_ = true;
  last_plan_s_ = -1e9;
  no_path_since_s_ = -1.0;
  blocked_since_s_ = -1.0;
  attempts_ = 0;
  last_failure_.clear();
}

void PassageGuide::stop() {
  stage_ = Stage::inactive;
  path_.clear();
  passage_.reset();
}

void PassageGuide::moveGoal(const core::Pose2D& goal) {
  goal_ = goal;
  need_plan_ = true;
}

void PassageGuide::resumeAfterPause() {
  if (stage_ == Stage::inactive)
    return;
  if (stage_ == Stage::traverse || stage_ == Stage::backing)
    stage_ = Stage::to_pre;  // chooseStage decides again (on the axis: traverse)
  need_plan_ = true;
  no_path_since_s_ = -1.0;
  blocked_since_s_ = -1.0;
  stage_best_m_ = 1e9;
  stage_best_s_ = -1.0;
}

void PassageGuide::onScan(const agent::LidarScan& scan, const core::Pose2D& scan_pose,
                          const std::vector<bool>& person_beams) {
  if (stage_ == Stage::inactive || grid_.empty())
    return;
  // The returns in the odometry frame, each with its beam's person flag.
  const core::Pose2D sensor = core::compose(scan_pose, scan.sensor_pose);
  const bool flags = person_beams.size() == scan.ranges_m.size();
  std::vector<Eigen::Vector2d> pts;
  std::vector<bool> clear_only;
  pts.reserve(scan.ranges_m.size());
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    if (!scan.isReturn(i))
      continue;
    const double r = scan.ranges_m[i];
    const double a = scan.angle_rad(i);
    pts.push_back(core::transformPoint(sensor, {r * std::cos(a), r * std::sin(a)}));
    if (flags)
      clear_only.push_back(person_beams[i]);
  }
  grid_.insertScan(xy(sensor), pts, clear_only);
}

void PassageGuide::plan(double now_s, const Eigen::Vector2d& p) {
  last_plan_s_ = now_s;
  need_plan_ = false;
  if (!grid_.contains(p) || !grid_.contains(xy(goal_)))
    resetGrid(p, xy(goal_));  // left the grid (a long way round): start a new one
  grid_.computeClearance(2.0);
  path_ = planPath(grid_, p, xy(goal_), plan_params_);
  if (path_.empty()) {
    if (no_path_since_s_ < 0.0)
      no_path_since_s_ = now_s;
    if (stage_ != Stage::traverse)
      passage_.reset();
    return;
  }
  no_path_since_s_ = -1.0;
  std::optional<Passage> found =
      findPassage(grid_, path_, half_width_m_ + config_.narrow_extra_m, config_.lookahead_m);
  // One already driven through (we are past it) is not a passage any more.
  if (found) {
    for (const Passage& done : passed_) {
      if ((done.centre_m - found->centre_m).norm() < 0.3 &&
          (p - done.centre_m).dot(done.axis) > 0.0) {
        found.reset();
        break;
      }
    }
  }
  if (stage_ == Stage::traverse || stage_ == Stage::backing)
    return;  // committed: the passage stays as it was
  passage_ = found;
}

void PassageGuide::chooseStage(const Eigen::Vector2d& p) {
  if (!passage_) {
    stage_ = Stage::free;
    return;
  }
  const Passage& q = *passage_;
  const Eigen::Vector2d n(-q.axis.y(), q.axis.x());
  const double s = (p - q.centre_m).dot(q.axis), e = (p - q.centre_m).dot(n);
  const Stage before = stage_;
  if (s > -0.35 && s < 0.35 && std::abs(e) < 0.08)
    stage_ = Stage::traverse;  // in the opening already
  else if (s <= -0.35 && s > -(config_.pre_distance_m + 0.6) && std::abs(e) < 0.1)
    stage_ = Stage::traverse;  // on the axis before it
  else
    stage_ = Stage::to_pre;
  if (stage_ != before) {
    stage_best_m_ = 1e9;
    stage_best_s_ = -1.0;
    blocked_since_s_ = -1.0;
  }
}

GuideCommand PassageGuide::update(double now_s, const core::Pose2D& pose, double v_mps, double dt_s,
                                  const std::vector<Eigen::Vector2d>& obstacles_base) {
  GuideCommand out;
  if (stage_ == Stage::inactive || grid_.empty())
    return out;
  const Eigen::Vector2d p = xy(pose);
  if (stage_ != Stage::backing && (need_plan_ || now_s - last_plan_s_ >= config_.plan_period_s))
    plan(now_s, p);

  if (stage_ == Stage::backing) {
    const double moved = (p - xy(backing_from_)).norm();
    const core::Pose2D back{-0.1, 0.0, 0.0};
    bool rear_clear = true;
    for (const auto& o : obstacles_base) {
      const Eigen::Vector2d local = core::transformPoint(core::inverse(back), o);
      if (local.x() < 0.0 && pointInInflatedPolygon(robot_.footprint_m, local, 0.03)) {
        rear_clear = false;
        break;
      }
    }
    if (moved >= config_.backup_m || now_s > backing_until_s_ || !rear_clear) {
      stage_ = Stage::free;
      need_plan_ = true;
      out.kind = GuideCommand::Kind::drive;  // one stop, then plan again
      out.progress = true;
      return out;
    }
    out.kind = GuideCommand::Kind::drive;
    out.v_mps = -0.1;
    out.progress = true;
    return out;
  }

  if (no_path_since_s_ >= 0.0 && now_s - no_path_since_s_ > config_.no_path_s) {
    no_path_since_s_ = now_s;
    return recover(now_s, pose, "no way");
  }
  if (stage_ == Stage::free || stage_ == Stage::to_pre)
    chooseStage(p);
  if (stage_ == Stage::free)
    return out;

  const Passage& q = *passage_;
  if (stage_ == Stage::to_pre) {
    const Eigen::Vector2d pre = q.centre_m - config_.pre_distance_m * q.axis;
    const double d = (p - pre).norm();
    if (stage_best_s_ < 0.0 || d < stage_best_m_ - 0.05) {
      stage_best_m_ = d;
      stage_best_s_ = now_s;
      out.progress = true;
    }
    if (now_s - stage_best_s_ > config_.no_progress_s)
      return recover(now_s, pose, "no progress toward the door");
    if (d < 0.2) {  // the navigator's arrival distance: the axis follower does the rest
      stage_ = Stage::traverse;
      stage_best_s_ = -1.0;
      blocked_since_s_ = -1.0;
      return traverse(now_s, pose, v_mps, dt_s, obstacles_base);
    }
    out.kind = GuideCommand::Kind::via;
    out.via = {pre.x(), pre.y(), std::atan2(q.axis.y(), q.axis.x())};
    return out;
  }
  return traverse(now_s, pose, v_mps, dt_s, obstacles_base);
}

bool PassageGuide::pathIsClear(const core::Pose2D& pose, double v_mps, double w_radps,
                               const std::vector<Eigen::Vector2d>& obstacles_base) const {
  (void)pose;
  // Poses along the commanded arc over 0.6 s (base frame now), the footprint 1 cm larger.
  for (const double t : {0.2, 0.4, 0.6}) {
    const double th = w_radps * t;
    core::Pose2D q;
    if (std::abs(w_radps) < 1e-6) {
      q = {v_mps * t, 0.0, 0.0};
    } else {
      const double r = v_mps / w_radps;
      q = {r * std::sin(th), r * (1.0 - std::cos(th)), th};
    }
    const core::Pose2D inv = core::inverse(q);
    for (const auto& o : obstacles_base) {
      if (o.squaredNorm() > 1.0)
        continue;
      if (pointInInflatedPolygon(robot_.footprint_m, core::transformPoint(inv, o), 0.01))
        return false;
    }
  }
  return true;
}

GuideCommand PassageGuide::traverse(double now_s, const core::Pose2D& pose, double v_mps,
                                    double dt_s,
                                    const std::vector<Eigen::Vector2d>& obstacles_base) {
  GuideCommand out;
  out.kind = GuideCommand::Kind::drive;
  const Passage& q = *passage_;
  const Eigen::Vector2d p = xy(pose);
  const double s = (p - q.centre_m).dot(q.axis);
  if (s >= config_.post_distance_m) {
    passed_.push_back(q);
    passage_.reset();
    stage_ = Stage::free;
    need_plan_ = true;
    attempts_ = 0;
    out.progress = true;
    return out;  // one stop, then the navigator goes on
  }
  if (stage_best_s_ < 0.0 || s > stage_best_m_ + 0.05) {
    stage_best_m_ = s;
    stage_best_s_ = now_s;
    out.progress = true;
  }
  if (now_s - stage_best_s_ > config_.no_progress_s)
    return recover(now_s, pose, "no progress through the door");

  // Follow the axis line: a look-ahead point on it, turn in place when far off its direction.
  const double s_target = std::min(s + 0.4, config_.post_distance_m + 0.2);
  const Eigen::Vector2d target = q.centre_m + s_target * q.axis;
  const Eigen::Vector2d to = target - p;
  const double alpha = wrapAngle(std::atan2(to.y(), to.x()) - pose.yaw_rad);
  const double w_max = core::degToRad(robot_.max_turn_rate_dps) * 0.6;
  double v = 0.0, w = 0.0;
  if (std::abs(alpha) > 0.25) {
    w = std::clamp(2.0 * alpha, -w_max, w_max);
  } else {
    const double v_goal = config_.traverse_speed_mps * (1.0 - std::abs(alpha) / 0.5);
    const double dv = std::max(0.05, robot_.max_accel_mps2) * std::max(dt_s, 0.02);
    v = std::clamp(v_goal, std::max(0.0, v_mps) - 2.0 * dv, std::max(0.0, v_mps) + dv);
    v = std::max(0.05, v);
    w = std::clamp(2.0 * v * std::sin(alpha) / std::max(0.2, to.norm()) + 1.0 * alpha, -w_max,
                   w_max);
  }
  if (!pathIsClear(pose, v, w, obstacles_base)) {
    if (blocked_since_s_ < 0.0)
      blocked_since_s_ = now_s;
    if (now_s - blocked_since_s_ > 1.5)
      return recover(now_s, pose, "something in the way in the door");
    out.v_mps = 0.0;
    out.w_radps = 0.0;
    return out;
  }
  blocked_since_s_ = -1.0;
  out.v_mps = v;
  out.w_radps = w;
  return out;
}

GuideCommand PassageGuide::recover(double now_s, const core::Pose2D& pose,
                                   const std::string& what) {
  ++attempts_;
  last_failure_ = what;
  const std::optional<Passage> stuck_at = passage_;
  if (stuck_at)
    grid_.addPenalty(stuck_at->centre_m, 0.3, 30.0);
  if (attempts_ > config_.max_attempts) {
    GuideCommand out;
    out.kind = GuideCommand::Kind::failed;
    const double robot_width_m = 2.0 * half_width_m_;
    if (stuck_at) {
      const Passage& q = *stuck_at;
      if (q.width_m < robot_width_m + 0.05) {
        out.reason = "blocked: the door at " + at(q.centre_m) + " is narrower than the robot (" +
                     fmt(q.width_m) + " m, the robot is " + fmt(robot_width_m) + " m wide)";
      } else {
        out.reason = "blocked: could not get through the door at " + at(q.centre_m) + " (" +
                     fmt(q.width_m) + " m wide): " + what;
      }
    } else {
      const Eigen::Vector2d p = xy(pose);
      grid_.computeClearance(2.0);
      const auto gap = findNarrowGap(grid_, p, xy(goal_), plan_params_);
      if (gap) {
        out.reason = "blocked: the door at " + at(gap->centre_m) + " is narrower than the robot (" +
                     fmt(gap->width_m) + " m wide, the robot is " + fmt(robot_width_m) +
                     " m wide and needs " + fmt(robot_width_m + 2.0 * plan_params_.margin_m) +
                     " m)";
      } else if (path_.empty()) {
        out.reason = "blocked: no opening found in the wall ahead";
      } else {
        out.reason = "blocked: " + what;
      }
    }
    stage_ = Stage::inactive;
    return out;
  }
  passage_.reset();
  stage_ = Stage::backing;
  backing_from_ = pose;
  backing_until_s_ = now_s + config_.backup_m / 0.1 + 1.0;
  GuideCommand out;
  out.kind = GuideCommand::Kind::drive;
  out.progress = true;
  return out;
}

}  // namespace clickgo::nav
