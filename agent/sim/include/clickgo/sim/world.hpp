#pragma once
/// @file world.hpp
/// @brief The world file of SPEC §2.

#include <array>
#include <string>
#include <vector>

#include "clickgo/core/types.hpp"

namespace clickgo::sim {

struct Obstacle {
  enum class Type { box, wall, cylinder } type = Type::box;
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();  ///< box, cylinder
  Eigen::Vector2d size_m = Eigen::Vector2d::Zero();    ///< box
  double yaw_deg = 0.0;                                ///< box
  Eigen::Vector2d from_m = Eigen::Vector2d::Zero();    ///< wall
  Eigen::Vector2d to_m = Eigen::Vector2d::Zero();      ///< wall
  double thickness_m = 0.1;                            ///< wall
  double radius_m = 0.0;                               ///< cylinder
  double height_m = 1.0;
  /// The obstacle's footprint as a polygon (cylinders approximated, 32 sides).
  core::Polygon2D polygon() const;
};

struct Mover {
  double radius_m = 0.25;
  double height_m = 1.7;
  double speed_mps = 0.8;
  std::vector<Eigen::Vector2d> path_m;  ///< back and forth along it
  /// Position at time t_s.
  Eigen::Vector2d positionAt(double t_s) const;
};

struct FloorMark {
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d size_m{1.0, 0.6};
  double yaw_deg = 0.0;
  std::array<int, 3> color_rgb{220, 30, 30};
};

struct World {
  std::string name;
  std::string file;
  std::array<double, 4> bounds_m{-5, 5, -5, 5};  ///< x_min, x_max, y_min, y_max
  std::vector<Obstacle> obstacles;
  std::vector<Mover> movers;
  std::vector<FloorMark> floor_marks;
  core::Pose2D start;
  core::Pose2D goal;
  double timeout_s = 60.0;
};

/// Reads a world file; throws core::ConfigError naming the file and key.
World loadWorld(const std::string& path);

}  // namespace clickgo::sim
