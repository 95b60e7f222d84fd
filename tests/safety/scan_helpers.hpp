#pragma once
// Builds lidar scans of simple scenes for the safety tests.

#include <cmath>
#include <limits>

#include "clickgo/agent/robot_driver.hpp"
#include "clickgo/core/types.hpp"

namespace clickgo::safety::test {

/// The example robot footprint of docs/CONTRACT.md §Robot file.
inline core::Polygon2D footprint() {
  return {{0.25, 0.22}, {-0.25, 0.22}, {-0.25, -0.22}, {0.25, -0.22}};
}

/// A 360-beam scan from a sensor at (sx, 0) in the base frame seeing an infinite wall
/// x = wall_x_m (base frame); wall_x_m may be negative (a wall behind).
inline agent::LidarScan wallScan(double wall_x_m, double stamp_s = 0.0, double sx = 0.15) {
  agent::LidarScan s;
  s.stamp_s = stamp_s;
  s.angle_min_rad = -core::kPi;
  s.angle_increment_rad = 2.0 * core::kPi / 360.0;
  s.range_max_m = 6.0;
  s.sensor_pose = {sx, 0.0, 0.0};
  s.ranges_m.resize(360);
  for (int i = 0; i < 360; ++i) {
    const double a = s.angle_rad(static_cast<std::size_t>(i));
    const double dx = std::cos(a);
    const double gap = wall_x_m - sx;
    float r = std::numeric_limits<float>::quiet_NaN();
    if (std::abs(dx) > 1e-6 && gap / dx > 0.0) {
      const double range = gap / dx;
      if (range < s.range_max_m) {
        r = static_cast<float>(range);
      }
    }
    s.ranges_m[i] = r;
  }
  return s;
}

/// An empty scan (no returns).
inline agent::LidarScan emptyScan(double stamp_s = 0.0) {
  agent::LidarScan s = wallScan(100.0, stamp_s);
  return s;
}

}  // namespace clickgo::safety::test
