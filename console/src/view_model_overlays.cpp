// ConsoleViewModel: the geometry part (hover checks, overlays, mini-map content).
#include <cmath>

#include "clickgo/console/view_model.hpp"

namespace clickgo::console {

namespace {

core::Polygon2D placeFootprint(const core::Polygon2D& footprint, const Eigen::Vector2d& at,
                               double yaw_rad) {
  const core::Pose2D pose{at.x(), at.y(), yaw_rad};
  core::Polygon2D out;
  out.reserve(footprint.size());
  for (const auto& c : footprint) {
    out.push_back(core::transformPoint(pose, c));
  }
  return out;
}

/// Shaft and head of an arrow on the floor, from `at` along `yaw_rad`.
std::vector<core::Polygon2D> floorArrow(const Eigen::Vector2d& at, double yaw_rad,
                                        double length_m) {
  const Eigen::Vector2d dir(std::cos(yaw_rad), std::sin(yaw_rad));
  const Eigen::Vector2d tip = at + length_m * dir;
  const double head = 0.35 * length_m;
  auto side = [&](double a) {
    return Eigen::Vector2d(tip +
                           head * Eigen::Vector2d(std::cos(yaw_rad + a), std::sin(yaw_rad + a)));
  };
  return {{at, tip}, {side(2.5), tip, side(-2.5)}};
}

void appendProjected(const core::Projector& p, const core::Polygon2D& poly, bool closed,
                     core::PixelPolylines* out) {
  const auto pieces = p.projectFloorPolyline(poly, closed);
  out->insert(out->end(), pieces.begin(), pieces.end());
}

/// The planned path up to where it first comes nearest to the goal, then the goal: the
/// navigator's path may be a PTG trajectory running on past the goal with the goal appended.
std::vector<core::Pose2D> pathToGoal(const std::vector<core::Pose2D>& poses,
                                     const core::Pose2D& goal) {
  auto dist = [&](const core::Pose2D& p) { return std::hypot(p.x_m - goal.x_m, p.y_m - goal.y_m); };
  std::size_t n = poses.size();
  while (n > 0 && dist(poses[n - 1]) < 1e-3) {
    --n;  // the goal itself, appended
  }
  if (n == 0) {
    return poses;
  }
  double best = 1e18;
  for (std::size_t i = 0; i < n; ++i) {
    best = std::min(best, dist(poses[i]));
  }
  std::size_t cut = 0;
  while (cut < n && dist(poses[cut]) > best + 0.02) {
    ++cut;
  }
  std::vector<core::Pose2D> out(poses.begin(), poses.begin() + static_cast<long>(cut) + 1);
  out.push_back(goal);
  return out;
}

}  // namespace

std::optional<core::Projector> ConsoleViewModel::shownProjector() const {
  if (!has_robot_ || !has_frame_) {
    return std::nullopt;
  }
  return core::Projector(rig_.camera(), rig_.baseToOptical(frame_.meta.joints_deg),
                         robot_.robot.max_range_m);
}

std::optional<core::LidarView> ConsoleViewModel::scanInShownFrame() const {
  if (!has_scan_ || !has_frame_) {
    return std::nullopt;
  }
  std::vector<double> angles(scan_.angles_rad.begin(), scan_.angles_rad.end());
  std::vector<double> ranges(scan_.ranges_m.begin(), scan_.ranges_m.end());
  const core::Pose2D frame_T_scanbase =
      core::compose(core::inverse(frame_.meta.odom_pose), scan_.odom_pose);
  return core::makeLidarView(angles, ranges, scan_.range_max_m, scan_.sensor_pose,
                             frame_T_scanbase);
}

std::optional<double> ConsoleViewModel::defaultHeadingInShownFrame() const {
  if (!has_frame_) {
    return std::nullopt;
  }
  if (!has_odom_) {
    return 0.0;
  }
  return core::wrapAngle(odom_.pose.yaw_rad - frame_.meta.odom_pose.yaw_rad);
}

std::optional<double> ConsoleViewModel::previewHeading() const {
  if (pressing_) {
    return drag_heading_;
  }
  if (cursor_m_ && cursor_turn_deg_ != 0.0) {
    return core::wrapAngle(defaultHeadingInShownFrame().value_or(0.0) +
                           core::degToRad(cursor_turn_deg_));
  }
  return std::nullopt;
}

void ConsoleViewModel::hoverAt(const core::Pixel& frame_px) {
  cursor_m_.reset();  // the pointer takes the preview over from the keyboard cursor
  checkHover(frame_px);
}

void ConsoleViewModel::checkHover(const core::Pixel& frame_px) {
  hover_.active = true;
  hover_.pixel = frame_px;
  const auto proj = shownProjector();
  if (!proj) {
    hover_.hit = core::FloorHit{core::Refusal::stale_frame, Eigen::Vector2d::Zero()};
    emit changed();
    return;
  }
  hover_.yaw_rad = previewHeading().value_or(defaultHeadingInShownFrame().value_or(0.0));
  const auto scan = scanInShownFrame();
  hover_.hit = core::checkClick(*proj, frame_px, scan ? &*scan : nullptr, robot_.robot.footprint_m,
                                hover_.yaw_rad);
  emit changed();
}

void ConsoleViewModel::clearHover() {
  if (hover_.active && !pressing_ && !cursor_m_) {
    hover_.active = false;
    emit changed();
  }
}

VideoOverlays ConsoleViewModel::videoOverlays() const {
  VideoOverlays o;
  const auto proj = shownProjector();
  if (!proj) {
    return o;
  }
  const core::Pose2D frame_T_odom = core::inverse(frame_.meta.odom_pose);

  // Lidar points on the floor.
  if (const auto scan = scanInShownFrame()) {
    for (std::size_t i = 0; i < scan->ranges_m.size() && i < scan->angles_rad.size(); ++i) {
      const double r = scan->ranges_m[i];
      if (!std::isfinite(r) || r <= 0.0 || r >= scan->range_max_m) {
        continue;
      }
      const Eigen::Vector2d p = scan->origin_m + r * Eigen::Vector2d(std::cos(scan->angles_rad[i]),
                                                                     std::sin(scan->angles_rad[i]));
      const core::PixelHit px = proj->floorToPixel(p);
      if (px.ok()) {
        o.lidar_px.push_back(px.pixel);
      }
    }
  }

  // Planned path as a ribbon on the floor.
  const auto path = pathToGoal(path_.poses, nav_.goal);
  if (path.size() >= 2 && goalActive()) {
    core::Polygon2D centre;
    for (const auto& pose : path) {
      centre.push_back(core::transformPoint(frame_T_odom, {pose.x_m, pose.y_m}));
    }
    core::Polygon2D left;
    core::Polygon2D right;
    const double hw = options_.path_half_width_m;
    for (std::size_t i = 0; i < centre.size(); ++i) {
      const Eigen::Vector2d a = centre[i == 0 ? 0 : i - 1];
      const Eigen::Vector2d b = centre[i + 1 < centre.size() ? i + 1 : i];
      Eigen::Vector2d t = b - a;
      if (t.norm() < 1e-9) {
        t = Eigen::Vector2d(1.0, 0.0);
      }
      const Eigen::Vector2d n = Eigen::Vector2d(-t.y(), t.x()).normalized();
      left.push_back(centre[i] + hw * n);
      right.push_back(centre[i] - hw * n);
    }
    core::Polygon2D ribbon = left;
    ribbon.insert(ribbon.end(), right.rbegin(), right.rend());
    appendProjected(*proj, ribbon, true, &o.path_ribbon);
    appendProjected(*proj, centre, false, &o.path_centre);
  }

  // The goal with its final heading.
  if (goalActive()) {
    const core::Pose2D g = core::compose(frame_T_odom, nav_.goal);
    const Eigen::Vector2d at(g.x_m, g.y_m);
    appendProjected(*proj, placeFootprint(robot_.robot.footprint_m, at, g.yaw_rad), true,
                    &o.goal_footprint);
    for (const auto& piece : floorArrow(at, g.yaw_rad, 0.5)) {
      appendProjected(*proj, piece, false, &o.goal_arrow);
    }
  }

  // The hover preview.
  if (hover_.active) {
    o.hover_active = true;
    o.keyboard_cursor = cursor_m_.has_value();
    o.hover_pixel = hover_.pixel;
    o.hover_ok = hover_.hit.ok();
    if (const auto heading = previewHeading()) {
      o.heading_turn_deg =
          core::radToDeg(core::wrapAngle(*heading - defaultHeadingInShownFrame().value_or(0.0)));
    }
    o.hover_text = o.hover_ok ? "Click to drive here"
                              : core::refusalMessage(hover_.hit.refusal, robot_.robot.max_range_m);
    if (hover_.hit.ok() || hover_.hit.refusal == core::Refusal::on_obstacle ||
        hover_.hit.refusal == core::Refusal::beyond_range) {
      core::Projector unlimited(proj->camera(), proj->baseToOptical(), 1e6);
      const core::FloorHit floor = unlimited.pixelToFloor(hover_.pixel);
      if (floor.ok()) {
        appendProjected(*proj,
                        placeFootprint(robot_.robot.footprint_m, floor.point_m, hover_.yaw_rad),
                        true, &o.hover_footprint);
        if (const auto heading = previewHeading()) {
          for (const auto& piece : floorArrow(floor.point_m, *heading, 0.5)) {
            appendProjected(*proj, piece, false, &o.drag_arrow);
          }
        }
      }
    }
  }
  return o;
}

MapContent ConsoleViewModel::mapContent() const {
  MapContent m;
  if (has_robot_) {
    m.footprint_m = robot_.robot.footprint_m;
  }
  const bool have_pose = has_odom_ || has_frame_;
  const core::Pose2D odom_T_base = has_odom_ ? odom_.pose : frame_.meta.odom_pose;
  const core::Pose2D base_T_odom = core::inverse(odom_T_base);
  if (has_scan_) {
    const core::Pose2D base_T_scan =
        have_pose ? core::compose(base_T_odom, scan_.odom_pose) : core::Pose2D{};
    const core::Pose2D sensor = core::compose(base_T_scan, scan_.sensor_pose);
    for (std::size_t i = 0; i < scan_.ranges_m.size() && i < scan_.angles_rad.size(); ++i) {
      const double r = scan_.ranges_m[i];
      if (!std::isfinite(r) || r <= 0.0 || r >= scan_.range_max_m) {
        continue;
      }
      const double a = scan_.angles_rad[i];
      m.lidar_m.push_back(core::transformPoint(sensor, {r * std::cos(a), r * std::sin(a)}));
    }
  }
  if (goalActive() && have_pose) {
    for (const auto& p : pathToGoal(path_.poses, nav_.goal)) {
      m.path_m.push_back(core::transformPoint(base_T_odom, {p.x_m, p.y_m}));
    }
    m.goal = core::compose(base_T_odom, nav_.goal);
  }
  return m;
}

}  // namespace clickgo::console
