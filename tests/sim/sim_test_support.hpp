#pragma once
/// @file sim_test_support.hpp
/// @brief Helpers of the simulator tests: the webot preset, worlds written to temp files.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "clickgo/core/robot_config.hpp"
#include "clickgo/sim/simulator.hpp"

namespace clickgo::sim::test {

inline std::string resourceDir() {
  return CLICKGO_RESOURCE_DIR;
}
inline std::string worldPath(const std::string& name) {
  return resourceDir() + "/worlds/" + name + ".yaml";
}
inline core::RobotConfig webot() {
  return core::loadRobotConfig(resourceDir() + "/robots/webot.yaml");
}

/// Writes text to a unique temp file and returns its path.
inline std::string writeTemp(const std::string& text, const std::string& stem = "world") {
  static int counter = 0;
  const auto dir = std::filesystem::temp_directory_path() / "clickgo_sim_tests";
  std::filesystem::create_directories(dir);
  const auto path =
      dir / (stem + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}

/// An empty world (big bounds unless given), start at the origin facing +x.
inline World emptyWorld(double half_size_m = 50.0) {
  World w;
  w.name = "test";
  w.file = "test.yaml";
  w.bounds_m = {-half_size_m, half_size_m, -half_size_m, half_size_m};
  return w;
}

inline Obstacle box(double x, double y, double sx, double sy, double h, double yaw_deg = 0.0) {
  Obstacle o;
  o.type = Obstacle::Type::box;
  o.center_m = {x, y};
  o.size_m = {sx, sy};
  o.height_m = h;
  o.yaw_deg = yaw_deg;
  return o;
}

inline Obstacle cylinder(double x, double y, double r, double h) {
  Obstacle o;
  o.type = Obstacle::Type::cylinder;
  o.center_m = {x, y};
  o.radius_m = r;
  o.height_m = h;
  return o;
}

inline Obstacle wall(double x0, double y0, double x1, double y1, double t, double h) {
  Obstacle o;
  o.type = Obstacle::Type::wall;
  o.from_m = {x0, y0};
  o.to_m = {x1, y1};
  o.thickness_m = t;
  o.height_m = h;
  return o;
}

/// Range of the beam nearest to angle a (sensor frame).
inline double beamAt(const agent::LidarScan& s, double angle_rad) {
  const double f = (angle_rad - s.angle_min_rad) / s.angle_increment_rad;
  long i = std::lround(f);
  const long n = static_cast<long>(s.ranges_m.size());
  i = ((i % n) + n) % n;
  return s.ranges_m[static_cast<std::size_t>(i)];
}

}  // namespace clickgo::sim::test
