#include "clickgo/core/types.hpp"

#include <cmath>

namespace clickgo::core {

Pose2D compose(const Pose2D& a, const Pose2D& b) {
  const double c = std::cos(a.yaw_rad);
  const double s = std::sin(a.yaw_rad);
  return Pose2D{a.x_m + c * b.x_m - s * b.y_m, a.y_m + s * b.x_m + c * b.y_m,
                wrapAngle(a.yaw_rad + b.yaw_rad)};
}

Pose2D inverse(const Pose2D& a) {
  const double c = std::cos(a.yaw_rad);
  const double s = std::sin(a.yaw_rad);
  return Pose2D{-c * a.x_m - s * a.y_m, s * a.x_m - c * a.y_m, wrapAngle(-a.yaw_rad)};
}

Eigen::Vector2d transformPoint(const Pose2D& p, const Eigen::Vector2d& local) {
  const double c = std::cos(p.yaw_rad);
  const double s = std::sin(p.yaw_rad);
  return Eigen::Vector2d(p.x_m + c * local.x() - s * local.y(),
                         p.y_m + s * local.x() + c * local.y());
}

double wrapAngle(double angle_rad) {
  if (!std::isfinite(angle_rad)) {
    return angle_rad;
  }
  double a = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (a <= 0.0) {
    a += 2.0 * kPi;
  }
  return a - kPi;
}

bool pointInPolygon(const Polygon2D& polygon, const Eigen::Vector2d& point) {
  bool inside = false;
  const size_t n = polygon.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > point.y()) != (b.y() > point.y())) {
      const double x_cross = a.x() + (point.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (point.x() < x_cross) {
        inside = !inside;
      }
    }
  }
  return inside;
}

}  // namespace clickgo::core
