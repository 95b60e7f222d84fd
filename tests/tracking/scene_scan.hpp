#pragma once
// Lidar scans ray-cast from simple 2-D scenes (walls as segments, people and posts as
// circles), for the tracking tests.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "clickgo/agent/robot_driver.hpp"
#include "clickgo/core/types.hpp"

namespace clickgo::tracking::test {

struct Circle {
  Eigen::Vector2d centre;
  double radius;
};
struct Segment {
  Eigen::Vector2d a, b;
};
struct Scene {
  std::vector<Circle> circles;
  std::vector<Segment> walls;
};

inline double rayCircle(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const Circle& c) {
  const Eigen::Vector2d oc = o - c.centre;
  const double b = oc.dot(d);
  const double disc = b * b - (oc.squaredNorm() - c.radius * c.radius);
  if (disc < 0.0)
    return std::numeric_limits<double>::infinity();
  const double t = -b - std::sqrt(disc);
  return t > 0.0 ? t : std::numeric_limits<double>::infinity();
}

inline double raySegment(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const Segment& s) {
  const Eigen::Vector2d e = s.b - s.a;
  const double den = d.x() * e.y() - d.y() * e.x();
  if (std::abs(den) < 1e-12)
    return std::numeric_limits<double>::infinity();
  const Eigen::Vector2d w = s.a - o;
  const double t = (w.x() * e.y() - w.y() * e.x()) / den;
  const double u = (w.x() * d.y() - w.y() * d.x()) / den;
  return (t > 0.0 && u >= 0.0 && u <= 1.0) ? t : std::numeric_limits<double>::infinity();
}

/// A 360-beam scan from the robot at `robot` (sensor at the base), with range noise.
inline agent::LidarScan castScan(const Scene& scene, const core::Pose2D& robot, double stamp_s,
                                 std::mt19937& rng, double noise_m = 0.01) {
  agent::LidarScan s;
  s.stamp_s = stamp_s;
  s.angle_increment_rad = 2.0 * M_PI / 360.0;
  s.angle_min_rad = -M_PI;
  s.range_max_m = 8.0;
  std::normal_distribution<double> n(0.0, noise_m);
  const Eigen::Vector2d o(robot.x_m, robot.y_m);
  for (int i = 0; i < 360; ++i) {
    const double a = robot.yaw_rad + s.angle_rad(static_cast<std::size_t>(i));
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    double t = std::numeric_limits<double>::infinity();
    for (const auto& c : scene.circles)
      t = std::min(t, rayCircle(o, d, c));
    for (const auto& w : scene.walls)
      t = std::min(t, raySegment(o, d, w));
    s.ranges_m.push_back(std::isfinite(t) && t < s.range_max_m
                             ? static_cast<float>(t + n(rng))
                             : std::numeric_limits<float>::quiet_NaN());
  }
  return s;
}

}  // namespace clickgo::tracking::test
