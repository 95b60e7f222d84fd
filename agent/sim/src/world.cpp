/// @file world.cpp
/// @brief Geometry of the world elements (obstacle footprints, mover motion).

#include "clickgo/sim/world.hpp"

#include <cmath>

namespace clickgo::sim {

core::Polygon2D Obstacle::polygon() const {
  core::Polygon2D poly;
  switch (type) {
    case Type::box: {
      const core::Pose2D pose{center_m.x(), center_m.y(), core::degToRad(yaw_deg)};
      const double hx = 0.5 * size_m.x();
      const double hy = 0.5 * size_m.y();
      // (+,+) (-,+) (-,-) (+,-): CCW in a y-up frame
      for (const Eigen::Vector2d& corner : {Eigen::Vector2d(hx, hy), Eigen::Vector2d(-hx, hy),
                                            Eigen::Vector2d(-hx, -hy), Eigen::Vector2d(hx, -hy)}) {
        poly.push_back(core::transformPoint(pose, corner));
      }
      break;
    }
    case Type::wall: {
      const Eigen::Vector2d d = to_m - from_m;
      const double len = d.norm();
      const Eigen::Vector2d u = len > 0.0 ? Eigen::Vector2d(d / len) : Eigen::Vector2d(1.0, 0.0);
      const Eigen::Vector2d n(-u.y() * 0.5 * thickness_m, u.x() * 0.5 * thickness_m);
      poly = {from_m - n, to_m - n, to_m + n, from_m + n};  // CCW
      break;
    }
    case Type::cylinder: {
      constexpr int kSides = 32;
      for (int i = 0; i < kSides; ++i) {
        const double a = 2.0 * core::kPi * i / kSides;
        poly.emplace_back(center_m.x() + radius_m * std::cos(a),
                          center_m.y() + radius_m * std::sin(a));
      }
      break;
    }
  }
  return poly;
}

double Mover::length_m() const {
  double length = 0.0;
  for (std::size_t i = 1; i < path_m.size(); ++i) {
    length += (path_m[i] - path_m[i - 1]).norm();
  }
  return length;
}

Eigen::Vector2d Mover::positionAt(double t_s) const {
  if (!std::isfinite(t_s) || t_s <= 0.0 || speed_mps <= 0.0) {
    return positionAtDistance(0.0);
  }
  return positionAtDistance(speed_mps * t_s);
}

Eigen::Vector2d Mover::positionAtDistance(double distance_m) const {
  if (path_m.empty()) {
    return Eigen::Vector2d::Zero();
  }
  double length_m = 0.0;
  for (std::size_t i = 1; i < path_m.size(); ++i) {
    length_m += (path_m[i] - path_m[i - 1]).norm();
  }
  if (length_m <= 0.0 || !std::isfinite(distance_m)) {
    return path_m.front();
  }
  double s = std::fmod(distance_m, 2.0 * length_m);
  if (s < 0.0) {
    s += 2.0 * length_m;  // walked "backwards" past the start: the same cycle
  }
  if (s > length_m) {
    s = 2.0 * length_m - s;  // on the way back
  }
  for (std::size_t i = 1; i < path_m.size(); ++i) {
    const double seg = (path_m[i] - path_m[i - 1]).norm();
    if (s <= seg || i + 1 == path_m.size()) {
      const double f = seg > 0.0 ? std::min(1.0, s / seg) : 0.0;
      return path_m[i - 1] + f * (path_m[i] - path_m[i - 1]);
    }
    s -= seg;
  }
  return path_m.back();
}

}  // namespace clickgo::sim
