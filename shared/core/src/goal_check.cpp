#include "clickgo/core/goal_check.hpp"

#include <cmath>
#include <limits>

namespace clickgo::core {
namespace {

bool validReturn(double r, double range_max_m) {
  return std::isfinite(r) && r > 0.0 && r <= range_max_m;
}

}  // namespace

LidarView makeLidarView(const std::vector<double>& angles_rad, const std::vector<double>& ranges_m,
                        double range_max_m, const Pose2D& sensor_in_base,
                        const Pose2D& target_T_scanbase) {
  LidarView view;
  const Pose2D sensor_in_target = compose(target_T_scanbase, sensor_in_base);
  view.origin_m = Eigen::Vector2d(sensor_in_target.x_m, sensor_in_target.y_m);
  view.range_max_m = range_max_m;
  const size_t n = std::min(angles_rad.size(), ranges_m.size());
  view.angles_rad.reserve(n);
  view.ranges_m.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    view.angles_rad.push_back(wrapAngle(angles_rad[i] + sensor_in_target.yaw_rad));
    view.ranges_m.push_back(ranges_m[i]);
  }
  return view;
}

Refusal checkFloorPoint(const Eigen::Vector2d& point_m, const LidarView& scan,
                        const Polygon2D& footprint_m, double yaw_rad,
                        const GoalCheckOptions& options) {
  const size_t n = std::min(scan.angles_rad.size(), scan.ranges_m.size());
  if (n == 0 || !point_m.allFinite()) {
    return Refusal::none;
  }
  // 1. The beam toward the point returns before it (minus the margin).
  const Eigen::Vector2d to_point = point_m - scan.origin_m;
  const double dist_m = to_point.norm();
  if (dist_m > 1e-6) {
    const double bearing = std::atan2(to_point.y(), to_point.x());
    size_t best = n;
    double best_diff = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < n; ++i) {
      const double diff = std::abs(wrapAngle(scan.angles_rad[i] - bearing));
      if (diff < best_diff) {
        best_diff = diff;
        best = i;
      }
    }
    // Beam spacing near the best beam; a beam farther away than that does not see the point.
    double spacing = 2.0 * kPi / static_cast<double>(n);
    if (n >= 2 && best < n) {
      const size_t other = best + 1 < n ? best + 1 : best - 1;
      spacing = std::max(std::abs(wrapAngle(scan.angles_rad[other] - scan.angles_rad[best])), 1e-6);
    }
    if (best < n && best_diff <= spacing) {
      const double r = scan.ranges_m[best];
      if (validReturn(r, scan.range_max_m) && r < dist_m - options.obstacle_margin_m) {
        return Refusal::on_obstacle;
      }
    }
  }
  // 2. A lidar point inside the footprint placed at the point.
  if (footprint_m.size() >= 3) {
    const Pose2D at{point_m.x(), point_m.y(), yaw_rad};
    const Pose2D to_local = inverse(at);
    for (size_t i = 0; i < n; ++i) {
      const double r = scan.ranges_m[i];
      if (!validReturn(r, scan.range_max_m)) {
        continue;
      }
      const Eigen::Vector2d hit = scan.origin_m + r * Eigen::Vector2d(std::cos(scan.angles_rad[i]),
                                                                      std::sin(scan.angles_rad[i]));
      if (pointInPolygon(footprint_m, transformPoint(to_local, hit))) {
        return Refusal::on_obstacle;
      }
    }
  }
  return Refusal::none;
}

FloorHit checkClick(const Projector& projector, const Pixel& pixel, const LidarView* scan,
                    const Polygon2D& footprint_m, double yaw_rad, const GoalCheckOptions& options) {
  FloorHit hit = projector.pixelToFloor(pixel);
  if (!hit.ok() || scan == nullptr) {
    return hit;
  }
  hit.refusal = checkFloorPoint(hit.point_m, *scan, footprint_m, yaw_rad, options);
  return hit;
}

}  // namespace clickgo::core
