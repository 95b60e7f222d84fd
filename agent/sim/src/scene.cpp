/// @file scene.cpp
/// @brief Solids, the analytic 2-D ray cast (ray-segment, ray-circle, bounds) and the
/// footprint collision test.

#include "scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace clickgo::sim::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

void finishPrism(Solid& s) {
  const std::size_t n = s.polygon.size();
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : s.polygon) {
    c += p;
  }
  s.center_m = c / static_cast<double>(n);
  s.radius_m = 0.0;
  s.normals.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d e = s.polygon[(i + 1) % n] - s.polygon[i];
    s.normals.push_back(Eigen::Vector2d(e.y(), -e.x()).normalized());  // outward for CCW
    s.radius_m = std::max(s.radius_m, (s.polygon[i] - s.center_m).norm());
  }
}

/// Ray (origin, unit dir) against segment a-b: distance or +inf.
double raySegment(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const Eigen::Vector2d& a,
                  const Eigen::Vector2d& b) {
  const Eigen::Vector2d e = b - a;
  const double den = cross(d, e);
  if (std::abs(den) < 1e-12) {
    return kInf;
  }
  const Eigen::Vector2d ao = a - o;
  const double t = cross(ao, e) / den;
  const double u = cross(ao, d) / den;
  if (t < 0.0 || u < 0.0 || u > 1.0) {
    return kInf;
  }
  return t;
}

/// Ray against a circle: first non-negative distance, 0 if the origin is inside, or +inf.
double rayCircle(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const Eigen::Vector2d& c,
                 double r) {
  const Eigen::Vector2d oc = o - c;
  const double b = oc.dot(d);
  const double cc = oc.squaredNorm() - r * r;
  if (cc <= 0.0) {
    return 0.0;
  }
  const double disc = b * b - cc;
  if (disc < 0.0 || b > 0.0) {
    return kInf;
  }
  return -b - std::sqrt(disc);
}

bool insideConvex(const Solid& s, const Eigen::Vector2d& p) {
  for (std::size_t i = 0; i < s.polygon.size(); ++i) {
    if (s.normals[i].dot(p - s.polygon[i]) > 0.0) {
      return false;
    }
  }
  return true;
}

bool segmentsIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d) {
  const double d1 = cross(b - a, c - a);
  const double d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c);
  const double d4 = cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

double pointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b) {
  const Eigen::Vector2d e = b - a;
  const double l2 = e.squaredNorm();
  const double f = l2 > 0.0 ? std::clamp((p - a).dot(e) / l2, 0.0, 1.0) : 0.0;
  return (a + f * e - p).norm();
}

}  // namespace

Solid solidOf(const Obstacle& o) {
  Solid s;
  s.height_m = o.height_m;
  switch (o.type) {
    case Obstacle::Type::cylinder:
      s.kind = Solid::Kind::cylinder;
      s.center_m = o.center_m;
      s.radius_m = o.radius_m;
      s.color_bgr = {150.f, 130.f, 70.f};  // steel blue
      break;
    case Obstacle::Type::wall:
      s.polygon = o.polygon();
      finishPrism(s);
      s.color_bgr = {200.f, 215.f, 225.f};  // off-white
      break;
    case Obstacle::Type::box:
      s.polygon = o.polygon();
      finishPrism(s);
      s.color_bgr = {60.f, 110.f, 165.f};  // wood brown
      break;
  }
  return s;
}

Solid solidOf(const Mover& m, const Eigen::Vector2d& position_m) {
  Solid s;
  s.kind = Solid::Kind::cylinder;
  s.center_m = position_m;
  s.radius_m = m.radius_m;
  s.height_m = m.height_m;
  s.color_bgr = {140.f, 70.f, 40.f};  // a person in a navy jacket
  return s;
}

Scene sceneWith(const World& world, const std::vector<Solid>& statics,
                const std::vector<Eigen::Vector2d>& mover_positions_m) {
  Scene scene;
  scene.bounds_m = world.bounds_m;
  scene.solids = statics;
  for (std::size_t i = 0; i < world.movers.size(); ++i) {
    scene.solids.push_back(solidOf(world.movers[i], i < mover_positions_m.size()
                                                        ? mover_positions_m[i]
                                                        : world.movers[i].positionAt(0.0)));
  }
  return scene;
}

void placeMovers(const std::vector<Eigen::Vector2d>& mover_positions_m, Scene& scene) {
  const std::size_t first = scene.solids.size() - mover_positions_m.size();
  for (std::size_t i = 0; i < mover_positions_m.size(); ++i) {
    scene.solids[first + i].center_m = mover_positions_m[i];
  }
}

bool circleTouchesPolygon(const Eigen::Vector2d& c, double r, const core::Polygon2D& poly) {
  if (core::pointInPolygon(poly, c)) {
    return true;
  }
  for (std::size_t i = 0; i < poly.size(); ++i) {
    if (pointSegmentDistance(c, poly[i], poly[(i + 1) % poly.size()]) < r) {
      return true;
    }
  }
  return false;
}

double circlePolygonGap(const Eigen::Vector2d& c, double r, const core::Polygon2D& poly) {
  double d = kInf;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    d = std::min(d, pointSegmentDistance(c, poly[i], poly[(i + 1) % poly.size()]));
  }
  return core::pointInPolygon(poly, c) ? -d - r : d - r;
}

double castRay(const Scene& scene, const Eigen::Vector2d& o, const Eigen::Vector2d& d,
               double min_height_m) {
  const auto& b = scene.bounds_m;
  if (o.x() <= b[0] || o.x() >= b[1] || o.y() <= b[2] || o.y() >= b[3]) {
    return 0.0;
  }
  // Exit from the bounds rectangle.
  double best = kInf;
  if (d.x() > 1e-12) {
    best = std::min(best, (b[1] - o.x()) / d.x());
  } else if (d.x() < -1e-12) {
    best = std::min(best, (b[0] - o.x()) / d.x());
  }
  if (d.y() > 1e-12) {
    best = std::min(best, (b[3] - o.y()) / d.y());
  } else if (d.y() < -1e-12) {
    best = std::min(best, (b[2] - o.y()) / d.y());
  }
  for (const Solid& s : scene.solids) {
    if (s.height_m < min_height_m) {
      continue;  // the beam passes over it
    }
    // Bounding-circle rejection.
    const Eigen::Vector2d oc = s.center_m - o;
    const double along = oc.dot(d);
    const double r = s.radius_m + 1e-9;
    if (along + r < 0.0 || along - r > best || std::abs(cross(d, oc)) > r) {
      continue;
    }
    if (s.kind == Solid::Kind::cylinder) {
      best = std::min(best, rayCircle(o, d, s.center_m, s.radius_m));
    } else {
      if (insideConvex(s, o)) {
        return 0.0;
      }
      const std::size_t n = s.polygon.size();
      for (std::size_t i = 0; i < n; ++i) {
        best = std::min(best, raySegment(o, d, s.polygon[i], s.polygon[(i + 1) % n]));
      }
    }
  }
  return best;
}

int firstContact(const Scene& scene, const core::Polygon2D& poly) {
  const auto& b = scene.bounds_m;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  double reach = 0.0;
  for (const auto& p : poly) {
    if (p.x() <= b[0] || p.x() >= b[1] || p.y() <= b[2] || p.y() >= b[3]) {
      return kContactBounds;
    }
    c += p;
  }
  c /= static_cast<double>(poly.size());
  for (const auto& p : poly) {
    reach = std::max(reach, (p - c).norm());
  }
  const std::size_t n = poly.size();
  for (std::size_t k = 0; k < scene.solids.size(); ++k) {
    const Solid& s = scene.solids[k];
    if ((s.center_m - c).norm() > s.radius_m + reach) {
      continue;
    }
    if (s.kind == Solid::Kind::cylinder) {
      if (circleTouchesPolygon(s.center_m, s.radius_m, poly)) {
        return static_cast<int>(k);
      }
      continue;
    }
    for (const auto& p : poly) {
      if (insideConvex(s, p)) {
        return static_cast<int>(k);
      }
    }
    for (const auto& q : s.polygon) {
      if (core::pointInPolygon(poly, q)) {
        return static_cast<int>(k);
      }
    }
    const std::size_t m = s.polygon.size();
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < m; ++j) {
        if (segmentsIntersect(poly[i], poly[(i + 1) % n], s.polygon[j], s.polygon[(j + 1) % m])) {
          return static_cast<int>(k);
        }
      }
    }
  }
  return kNoContact;
}

}  // namespace clickgo::sim::detail
