#pragma once
/// @file world.hpp
/// @brief The world file (docs/CONTRACT.md §World file).
///
/// Keys and defaults (everything in metres / degrees as the key names say):
/// - `name` (default: the file name without extension), `bounds_m` [x_min, x_max, y_min,
///   y_max] (required, min < max; outside is solid, seen as walls kWallHeight_m high).
/// - `obstacles` (default none): `type` box | wall | cylinder; box: `center_m`, `size_m`
///   (> 0), `yaw_deg` (0); wall: `from_m`, `to_m` (distinct), `thickness_m` (0.1, > 0);
///   cylinder: `center_m`, `radius_m` (> 0); all: `height_m` (> 0, required).
/// - `movers` (default none): `path_m` (>= 2 points), `speed_mps` (>= 0, required),
///   `radius_m` (0.25, > 0), `height_m` (1.7, > 0), `yields` (false, true | false: slows and
///   stops for a robot close ahead of it instead of walking on whatever happens),
///   `pause_s` (0, >= 0: stands this long at each end of its path).
/// - `floor_marks` (default none): `center_m`, `size_m` ([1.0, 0.6], > 0), `yaw_deg` (0),
///   `color_rgb` ([220, 30, 30], integers 0..255).
/// - `start` (required): `x_m`, `y_m`, `yaw_deg` (0); inside the bounds.
/// - `goal` (optional): `x_m`, `y_m`, `yaw_deg` (0); inside the bounds.
/// - `timeout_s` (default 60, > 0).
/// Unknown keys are refused too (they are typos more often than not).

#include <array>
#include <string>
#include <vector>

#include "clickgo/core/types.hpp"

namespace clickgo::sim {

/// @brief A static obstacle standing on the floor.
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

/// @brief A moving cylinder (a person) going back and forth along its path at speed_mps.
/// Two kinds (see simulator.hpp): `yields` false walks on whatever happens (the worst case:
/// it walks into a robot standing in its way), true slows and stops for a robot close ahead
/// of it and goes on when the way is clear. Either is blocked by the robot's body and turns
/// back after 2 s of waiting, so its position depends on the run, not only on the time.
struct Mover {
  double radius_m = 0.25;
  double height_m = 1.7;
  double speed_mps = 0.8;
  bool yields = false;                  ///< slows / stops for a robot ahead of it
  double pause_s = 0.0;                 ///< stands this long at each end of the path
  std::vector<Eigen::Vector2d> path_m;  ///< back and forth along it
  /// Length of the path (sum of its segments).
  double length_m() const;
  /// Position at time t_s walking freely without pauses (t = 0 at path_m[0]; reverses at
  /// each end).
  Eigen::Vector2d positionAt(double t_s) const;
  /// Position after walking distance_m along the back-and-forth path.
  Eigen::Vector2d positionAtDistance(double distance_m) const;
};

/// @brief A painted rectangle on the floor (the paper's target areas).
struct FloorMark {
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d size_m{1.0, 0.6};
  double yaw_deg = 0.0;
  std::array<int, 3> color_rgb{220, 30, 30};
};

/// Height of the walls that stand along the bounds (rendering; the lidar always sees them).
constexpr double kWallHeight_m = 2.5;

/// @brief A parsed, validated world file.
struct World {
  std::string name;
  std::string file;
  std::array<double, 4> bounds_m{-5, 5, -5, 5};  ///< x_min, x_max, y_min, y_max
  std::vector<Obstacle> obstacles;
  std::vector<Mover> movers;
  std::vector<FloorMark> floor_marks;
  core::Pose2D start;
  core::Pose2D goal;
  bool has_goal = false;  ///< false when the file has no `goal`
  double timeout_s = 60.0;
};

/// Reads a world file; throws core::ConfigError naming the file and key.
World loadWorld(const std::string& path);
/// Reads a world from YAML text with the same keys and checks as loadWorld; `source` names it
/// in messages and becomes World::file (and the default name's stem).
World loadWorldText(const std::string& yaml_text, const std::string& source);
/// Writes a world as a world file (every key explicit) that loadWorld reads back to the same
/// world; `header` lines, if any, go first as `#` comments.
std::string worldToYaml(const World& world, const std::vector<std::string>& header = {});

}  // namespace clickgo::sim
