#pragma once
/// @file scene.hpp
/// @brief Internal: the world as solids at one instant (static obstacles + movers), with the
/// 2-D ray cast the lidar uses and the footprint collision test of the physics.

#include <array>
#include <vector>

#include "clickgo/core/types.hpp"
#include "clickgo/sim/world.hpp"

namespace clickgo::sim::detail {

/// @brief A vertical solid standing on the floor: a convex prism or a cylinder.
struct Solid {
  enum class Kind { prism, cylinder } kind = Kind::prism;
  core::Polygon2D polygon;                             ///< prism footprint, CCW, convex
  std::vector<Eigen::Vector2d> normals;                ///< outward unit normal of edge i (i -> i+1)
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();  ///< cylinder centre / prism centroid
  double radius_m = 0.0;  ///< cylinder radius / prism bounding radius around center_m
  double height_m = 1.0;
  std::array<float, 3> color_bgr{150.f, 150.f, 150.f};  ///< base colour, 0..255
};

/// @brief Builds the solid of a static obstacle (boxes and walls become prisms).
Solid solidOf(const Obstacle& o);
/// @brief Builds the solid of a mover at a position.
Solid solidOf(const Mover& m, const Eigen::Vector2d& position_m);

/// @brief The world at one instant.
struct Scene {
  std::array<double, 4> bounds_m{-5, 5, -5, 5};
  std::vector<Solid> solids;
};

/// @brief Static solids plus the movers at the given positions (movers last, world order).
Scene sceneWith(const World& world, const std::vector<Solid>& statics,
                const std::vector<Eigen::Vector2d>& mover_positions_m);
/// @brief Moves the mover solids of a scene made by sceneWith.
void placeMovers(const std::vector<Eigen::Vector2d>& mover_positions_m, Scene& scene);
/// @brief True when a circle touches the polygon (edges or inside).
bool circleTouchesPolygon(const Eigen::Vector2d& c, double r, const core::Polygon2D& poly);

/// @brief Distance from the circle to the polygon's boundary (negative when the centre is
/// inside the polygon or the circle overlaps an edge).
double circlePolygonGap(const Eigen::Vector2d& c, double r, const core::Polygon2D& poly);

/// @brief Distance along a unit 2-D ray from `origin` to the first solid at least
/// `min_height_m` tall or to the bounds (outside is solid); 0 when origin is outside.
double castRay(const Scene& scene, const Eigen::Vector2d& origin, const Eigen::Vector2d& dir,
               double min_height_m);

constexpr int kNoContact = -1;
constexpr int kContactBounds = -2;
/// @brief What the polygon (world frame) touches first: the index of a solid, kContactBounds
/// when it leaves the bounds, kNoContact when it is free.
int firstContact(const Scene& scene, const core::Polygon2D& polygon_world);
/// @brief True when the polygon (world frame) touches a solid or leaves the bounds.
inline bool polygonCollides(const Scene& scene, const core::Polygon2D& polygon_world) {
  return firstContact(scene, polygon_world) != kNoContact;
}

}  // namespace clickgo::sim::detail
