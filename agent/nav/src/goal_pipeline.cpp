#include "clickgo/nav/goal_pipeline.hpp"

#include <cmath>
#include <exception>
#include <string>

#include "clickgo/core/goal_check.hpp"
#include "clickgo/core/projection.hpp"
#include "clickgo/nav/final_approach.hpp"

namespace clickgo::nav {

void FrameStore::add(std::uint64_t frame_id, FrameInfo info) {
  if (!std::isfinite(info.stamp_s))
    return;
  frames_[frame_id] = std::move(info);
  while (frames_.size() > capacity_) {
    // Drop the oldest by stamp.
    auto oldest = frames_.begin();
    for (auto it = frames_.begin(); it != frames_.end(); ++it) {
      if (it->second.stamp_s < oldest->second.stamp_s)
        oldest = it;
    }
    frames_.erase(oldest);
  }
}

std::optional<FrameInfo> FrameStore::find(std::uint64_t frame_id) const {
  const auto it = frames_.find(frame_id);
  if (it == frames_.end())
    return std::nullopt;
  return it->second;
}

void FrameStore::prune(double now_s, double keep_s) {
  for (auto it = frames_.begin(); it != frames_.end();) {
    if (it->second.stamp_s < now_s - keep_s) {
      it = frames_.erase(it);
    } else {
      ++it;
    }
  }
}

namespace {

GoalResult refuse(core::Refusal r, std::string message = {}) {
  GoalResult g;
  g.accepted = false;
  g.refusal = r;
  g.message = message.empty() ? std::string(core::refusalMessage(r)) : std::move(message);
  return g;
}

/// The latest scan re-expressed in the base frame at `base_pose` (odometry frame).
std::optional<core::LidarView> viewFrom(const ClickContext& ctx, const core::Pose2D& base_pose) {
  if (ctx.scan == nullptr || ctx.localizer == nullptr)
    return std::nullopt;
  const agent::LidarScan& s = *ctx.scan;
  auto scan_pose = ctx.localizer->poseAt(s.stamp_s);
  if (!scan_pose)
    scan_pose = ctx.localizer->pose();
  std::vector<double> angles, ranges;
  angles.reserve(s.ranges_m.size());
  ranges.reserve(s.ranges_m.size());
  for (std::size_t i = 0; i < s.ranges_m.size(); ++i) {
    angles.push_back(s.angle_rad(i));
    ranges.push_back(static_cast<double>(s.ranges_m[i]));
  }
  const core::Pose2D target_T_scanbase = core::compose(core::inverse(base_pose), *scan_pose);
  return core::makeLidarView(angles, ranges, s.range_max_m, s.sensor_pose, target_T_scanbase);
}

/// Footprint checks at a floor point: on_obstacle when a lidar point lies inside the
/// footprint placed there, unreachable when one lies within the clearance margin of it.
core::Refusal checkFootprint(const Eigen::Vector2d& point_base, double yaw_base,
                             const core::LidarView& view, const ClickContext& ctx) {
  const core::Polygon2D& fp = ctx.robot->footprint_m;
  const core::Pose2D at_goal{point_base.x(), point_base.y(), yaw_base};
  const core::Pose2D to_local = core::inverse(at_goal);
  const std::size_t n = std::min(view.angles_rad.size(), view.ranges_m.size());
  core::Refusal worst = core::Refusal::none;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = view.ranges_m[i];
    if (!std::isfinite(r) || r <= 0.0 || r >= view.range_max_m)
      continue;
    const Eigen::Vector2d p = view.origin_m + r * Eigen::Vector2d(std::cos(view.angles_rad[i]),
                                                                  std::sin(view.angles_rad[i]));
    const Eigen::Vector2d local = core::transformPoint(to_local, p);
    if (pointInInflatedPolygon(fp, local, 0.0))
      return core::Refusal::on_obstacle;
    if (pointInInflatedPolygon(fp, local, ctx.clearance_margin_m))
      worst = core::Refusal::unreachable;
  }
  return worst;
}

}  // namespace

GoalResult evaluateClick(const ClickGoal& goal, const ClickContext& ctx) {
  try {
    if (ctx.robot == nullptr || ctx.rig == nullptr || ctx.frames == nullptr ||
        ctx.localizer == nullptr) {
      return refuse(core::Refusal::unreachable, "the goal pipeline is not ready");
    }
    if (!std::isfinite(goal.pixel.u) || !std::isfinite(goal.pixel.v)) {
      return refuse(core::Refusal::outside_image, "The click position is not a finite number");
    }
    if (goal.heading_rad && !std::isfinite(*goal.heading_rad)) {
      return refuse(core::Refusal::unreachable, "The final heading is not a finite number");
    }
    const auto frame = ctx.frames->find(goal.frame_id);
    if (!frame)
      return refuse(core::Refusal::stale_frame, "Unknown video frame");
    const double age_s = ctx.now_s - frame->stamp_s;
    if (!(age_s <= ctx.stale_frame_s)) {
      return refuse(core::Refusal::stale_frame,
                    "The video frame is " + std::to_string(age_s) + " s old");
    }
    const auto pose_at_capture = ctx.localizer->poseAt(frame->stamp_s);
    if (!pose_at_capture) {
      return refuse(core::Refusal::stale_frame, "No robot pose at that frame's capture time");
    }
    const core::Projector projector(ctx.rig->camera(), ctx.rig->baseToOptical(frame->joints_deg),
                                    ctx.robot->max_range_m);
    const double yaw_base = goal.heading_rad.value_or(0.0);
    const auto view = viewFrom(ctx, *pose_at_capture);
    core::FloorHit hit = core::checkClick(projector, goal.pixel, view ? &*view : nullptr,
                                          ctx.robot->footprint_m, yaw_base);
    if (!hit.ok())
      return refuse(hit.refusal);
    if (view) {
      const core::Refusal r = checkFootprint(hit.point_m, yaw_base, *view, ctx);
      if (r != core::Refusal::none)
        return refuse(r);
    }
    GoalResult ok;
    ok.accepted = true;
    ok.goal_odom =
        core::compose(*pose_at_capture, core::Pose2D{hit.point_m.x(), hit.point_m.y(), yaw_base});
    ok.message = "accepted";
    return ok;
  } catch (const std::exception& e) {
    return refuse(core::Refusal::unreachable, std::string("goal pipeline error: ") + e.what());
  }
}

GoalResult evaluateOdomGoal(const core::Pose2D& goal_odom, const core::Pose2D& pose_now,
                            const ClickContext& ctx) {
  try {
    if (!std::isfinite(goal_odom.x_m) || !std::isfinite(goal_odom.y_m) ||
        !std::isfinite(goal_odom.yaw_rad)) {
      return refuse(core::Refusal::unreachable, "The goal is not a finite pose");
    }
    if (ctx.robot == nullptr)
      return refuse(core::Refusal::unreachable, "not ready");
    const core::Pose2D rel = core::compose(core::inverse(pose_now), goal_odom);
    const auto view = viewFrom(ctx, pose_now);
    if (view) {
      const core::Refusal r = checkFootprint({rel.x_m, rel.y_m}, rel.yaw_rad, *view, ctx);
      if (r != core::Refusal::none)
        return refuse(r);
    }
    GoalResult ok;
    ok.accepted = true;
    ok.goal_odom = goal_odom;
    ok.message = "accepted";
    return ok;
  } catch (const std::exception& e) {
    return refuse(core::Refusal::unreachable, std::string("goal pipeline error: ") + e.what());
  }
}

}  // namespace clickgo::nav
