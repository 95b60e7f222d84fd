/// @file suite_worlds.cpp
/// @brief The suite's world families: drawing a world from the seed, and the checks that make
/// it a fair trial (goal in view, lidar beam clear, free goal, a way to it).

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>

#include "clickgo/bench/suite.hpp"
#include "clickgo/core/camera_rig.hpp"

namespace clickgo::bench {
namespace {

using Vec = Eigen::Vector2d;

constexpr int kMaxAttempts = 400;
constexpr double kSettle_s = 0.5;  ///< the bench's settle time before the click

/// Portable random numbers (splitmix64): the same worlds with any standard library.
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53;
  }
  /// Uniform, rounded to `step` (worlds read well and replay exactly).
  double rounded(double lo, double hi, double step) {
    const double per_unit = std::round(1.0 / step);  // 100 for 0.01: 0.82, not 0.8200...01
    return std::clamp(std::round(uniform(lo, hi) * per_unit) / per_unit, lo, hi);
  }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  int integer(int lo, int hi) {  // inclusive
    return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1));
  }

 private:
  std::uint64_t state_;
};

std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
  Draw d(a ^ (b * 0xd6e8feb86659fd93ULL));
  return d.next();
}

double round3(double v) {
  return std::round(v * 1000.0) / 1000.0;
}
Vec round3(const Vec& v) {
  return {round3(v.x()), round3(v.y())};
}

Vec rotate(const Vec& v, double a_rad) {
  return {std::cos(a_rad) * v.x() - std::sin(a_rad) * v.y(),
          std::sin(a_rad) * v.x() + std::cos(a_rad) * v.y()};
}

double pointSegmentDistance(const Vec& p, const Vec& a, const Vec& b) {
  const Vec ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

double crossZ(const Vec& a, const Vec& b) {
  return a.x() * b.y() - a.y() * b.x();
}

bool segmentsCross(const Vec& a, const Vec& b, const Vec& c, const Vec& d) {
  const double d1 = crossZ(b - a, c - a), d2 = crossZ(b - a, d - a);
  const double d3 = crossZ(d - c, a - c), d4 = crossZ(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

/// Distance from a point to a polygon (0 inside).
double pointPolygonDistance(const Vec& p, const core::Polygon2D& poly) {
  if (core::pointInPolygon(poly, p))
    return 0.0;
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i)
    d = std::min(d, pointSegmentDistance(p, poly[i], poly[(i + 1) % poly.size()]));
  return d;
}

/// Distance between two polygons (0 when they overlap).
double polygonDistance(const core::Polygon2D& a, const core::Polygon2D& b) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      if (segmentsCross(a[i], a[(i + 1) % a.size()], b[j], b[(j + 1) % b.size()]))
        return 0.0;
    }
  }
  for (const Vec& p : a)
    d = std::min(d, pointPolygonDistance(p, b));
  for (const Vec& p : b)
    d = std::min(d, pointPolygonDistance(p, a));
  return d;
}

/// Distance between a segment and a polygon (0 when they meet).
double segmentPolygonDistance(const Vec& a, const Vec& b, const core::Polygon2D& poly) {
  return polygonDistance({a, b}, poly);
}

core::Polygon2D placedFootprint(const core::RobotConfig& robot, const core::Pose2D& pose) {
  core::Polygon2D out;
  for (const Vec& p : robot.footprint_m)
    out.push_back(core::transformPoint(pose, p));
  return out;
}

sim::Obstacle wallPiece(const Vec& from, const Vec& to) {
  sim::Obstacle o;
  o.type = sim::Obstacle::Type::wall;
  o.from_m = round3(from);
  o.to_m = round3(to);
  o.thickness_m = 0.1;
  o.height_m = 2.0;
  return o;
}

/// A wall through `center` along unit `u` across the bounds, with an opening of `width_m`
/// centred on `center`.
void addWallWithDoor(sim::World& w, const Vec& center, const Vec& u, double width_m) {
  double t_lo = -1e9, t_hi = 1e9;
  const auto& b = w.bounds_m;
  for (int k = 0; k < 2; ++k) {
    const double lo = k == 0 ? b[0] : b[2], hi = k == 0 ? b[1] : b[3];
    if (std::abs(u[k]) < 1e-9)
      continue;
    const double t1 = (lo - center[k]) / u[k], t2 = (hi - center[k]) / u[k];
    t_lo = std::max(t_lo, std::min(t1, t2));
    t_hi = std::min(t_hi, std::max(t1, t2));
  }
  if (t_lo < -width_m / 2 - 0.05)
    w.obstacles.push_back(wallPiece(center + t_lo * u, center - (width_m / 2) * u));
  if (t_hi > width_m / 2 + 0.05)
    w.obstacles.push_back(wallPiece(center + (width_m / 2) * u, center + t_hi * u));
}

sim::World baseWorld(const std::string& family, double goal_distance_m, double bearing_rad,
                     double x_margin_m, double half_width_m) {
  sim::World w;
  w.name = family;
  w.start = {0.0, 0.0, 0.0};
  const Vec g = round3(rotate({goal_distance_m, 0.0}, bearing_rad));
  w.goal = {g.x(), g.y(), 0.0};
  w.has_goal = true;
  w.bounds_m = {-1.2, round3(g.x() + x_margin_m), -half_width_m, half_width_m};
  w.timeout_s = 60.0;
  return w;
}

sim::World drawDoors(Draw& d, nlohmann::json& p) {
  const bool after_turn = d.chance(0.3);
  const double width = d.rounded(0.65, 1.0, 0.01);
  const double offset = d.rounded(-0.6, 0.6, 0.01);  // along the wall from the line
  const double angle_deg = d.rounded(-45.0, 45.0, 0.5);
  double bearing_deg = d.rounded(-8.0, 8.0, 0.5);
  double wall_distance = d.rounded(1.0, 1.6, 0.01);
  if (after_turn) {
    bearing_deg = (d.chance(0.5) ? 1.0 : -1.0) * d.rounded(18.0, 26.0, 0.5);
    wall_distance = d.rounded(0.8, 1.1, 0.01);
  }
  const double goal_distance = round3(std::min(3.2, wall_distance + d.rounded(1.0, 1.6, 0.01)));
  const double bearing = core::degToRad(bearing_deg);
  sim::World w = baseWorld("doors", goal_distance, bearing, 1.3, 2.5);
  const Vec line = rotate({1.0, 0.0}, bearing);
  const Vec normal(-line.y(), line.x());
  const Vec u = rotate(normal, core::degToRad(angle_deg));  // along the wall
  const Vec crossing = wall_distance * line;
  const Vec center = crossing + offset * u;
  addWallWithDoor(w, center, u, width);
  p = {{"variant", after_turn ? "after_turn" : "straight"},
       {"door_width_m", width},
       {"door_offset_m", offset},
       {"door_offset_perpendicular_m", round3(offset * u.dot(normal))},
       {"wall_angle_deg", angle_deg},
       {"wall_distance_m", wall_distance},
       {"goal_distance_m", goal_distance},
       {"goal_bearing_deg", bearing_deg}};
  return w;
}

sim::Mover person(double speed_mps, bool yields, std::vector<Vec> path, double pause_s = 0.0) {
  sim::Mover m;
  m.speed_mps = speed_mps;
  m.yields = yields;
  m.pause_s = pause_s;
  for (auto& q : path)
    m.path_m.push_back(round3(q));
  return m;
}

sim::World drawPeople(Draw& d, nlohmann::json& p) {
  static const char* kVariants[] = {"crossing", "pair", "head_on", "doorway"};
  const std::string variant = kVariants[d.integer(0, 3)];
  const bool yields = d.chance(0.5);
  const double speed = d.rounded(0.4, 1.2, 0.01);
  const double goal_distance = d.rounded(2.4, 3.2, 0.01);
  const double bearing_deg = d.rounded(-8.0, 8.0, 0.5);
  const double bearing = core::degToRad(bearing_deg);
  sim::World w = baseWorld("people", goal_distance, bearing, 1.8, 3.0);
  const auto world = [&](double along, double lateral) {
    return rotate({along, lateral}, bearing);
  };
  const double side = d.chance(0.5) ? 1.0 : -1.0;  // +1: from the left
  p = {{"variant", variant},
       {"yields", yields},
       {"speed_mps", speed},
       {"goal_distance_m", goal_distance},
       {"goal_bearing_deg", bearing_deg},
       {"side", side > 0 ? "left" : "right"}};
  const double edge = 2.6;  // lateral reach of the paths
  if (variant == "crossing" || variant == "pair") {
    const double x = d.rounded(0.9, goal_distance - 0.6, 0.01);
    // Meets the robot's path about when the robot (~0.3 m/s after the click) gets there.
    const double meet_s = kSettle_s + x / 0.3 + d.uniform(-1.5, 1.5);
    const double lateral = std::clamp(round3(speed * meet_s), 0.9, edge);
    w.movers.push_back(person(speed, yields, {world(x, side * lateral), world(x, -side * edge)}));
    if (variant == "pair")  // side by side, 0.65 m apart along the robot's path
      w.movers.push_back(
          person(speed, yields, {world(x + 0.65, side * lateral), world(x + 0.65, -side * edge)}));
    p["crossing_x_m"] = x;
    p["lateral_start_m"] = lateral;
  } else if (variant == "head_on") {
    const double lateral = d.rounded(-0.3, 0.3, 0.01);
    const double from = goal_distance + d.rounded(1.0, 1.5, 0.01);
    w.movers.push_back(person(speed, yields, {world(from, lateral), world(-0.9, lateral)}));
    p["lateral_m"] = lateral;
    p["start_along_m"] = from;
  } else {  // doorway: a wall with a door on the line; a person walks into it and stands
    const double wall_x = d.rounded(1.0, 1.4, 0.01);
    const double width = d.rounded(0.9, 1.0, 0.01);
    const double pause = d.rounded(2.0, 4.0, 0.1);
    addWallWithDoor(w, world(wall_x, 0.0), world(0.0, 1.0), width);
    const Vec from = world(wall_x + d.rounded(1.2, 1.8, 0.01), side * d.rounded(0.6, 1.2, 0.01));
    w.movers.push_back(person(speed, yields, {from, world(wall_x, 0.0)}, pause));
    p["wall_x_m"] = wall_x;
    p["door_width_m"] = width;
    p["pause_s"] = pause;
  }
  p["people"] = w.movers.size();
  return w;
}

sim::World drawClutter(Draw& d, nlohmann::json& p, const core::RobotConfig& robot) {
  const double goal_distance = d.rounded(2.0, 3.2, 0.01);
  const double bearing_deg = d.rounded(-12.0, 12.0, 0.5);
  const double bearing = core::degToRad(bearing_deg);
  sim::World w = baseWorld("clutter", goal_distance, bearing, 1.2, 2.5);
  const Vec goal(w.goal.x_m, w.goal.y_m);
  const core::Polygon2D start_fp = placedFootprint(robot, w.start);
  const core::Polygon2D goal_fp = placedFootprint(robot, w.goal);
  const int wanted = d.integer(5, 9);
  int boxes = 0, cylinders = 0, near_line = 0;
  double min_gap = std::numeric_limits<double>::infinity();
  const auto& b = w.bounds_m;
  for (int k = 0; k < wanted; ++k) {
    for (int tries = 0; tries < 30; ++tries) {
      const bool near = d.chance(0.6);
      Vec c;
      if (near) {
        c = rotate({d.uniform(0.6, goal_distance - 0.3),
                    (d.chance(0.5) ? 1.0 : -1.0) * d.uniform(0.25, 1.0)},
                   bearing);
      } else {
        c = {d.uniform(b[0] + 0.3, b[1] - 0.3), d.uniform(b[2] + 0.3, b[3] - 0.3)};
      }
      sim::Obstacle o;
      o.center_m = round3(c);
      if (d.chance(0.6)) {
        o.type = sim::Obstacle::Type::box;
        o.size_m = {d.rounded(0.3, 0.9, 0.01), d.rounded(0.3, 0.9, 0.01)};
        o.yaw_deg = d.rounded(0.0, 90.0, 1.0);
        o.height_m = d.rounded(0.35, 1.0, 0.01);
      } else {
        o.type = sim::Obstacle::Type::cylinder;
        o.radius_m = d.rounded(0.1, 0.3, 0.01);
        o.height_m = d.rounded(0.4, 1.1, 0.01);
      }
      const core::Polygon2D poly = o.polygon();
      const double gap = segmentPolygonDistance({0.0, 0.0}, goal, poly);
      if (gap < 0.08 || polygonDistance(poly, start_fp) < 0.35 ||
          polygonDistance(poly, goal_fp) < 0.35)
        continue;
      bool inside = true;
      for (const Vec& q : poly)
        inside = inside && q.x() > b[0] && q.x() < b[1] && q.y() > b[2] && q.y() < b[3];
      if (!inside)
        continue;
      w.obstacles.push_back(o);
      (o.type == sim::Obstacle::Type::box ? boxes : cylinders) += 1;
      near_line += near ? 1 : 0;
      min_gap = std::min(min_gap, gap);
      break;
    }
  }
  p = {{"goal_distance_m", goal_distance},
       {"goal_bearing_deg", bearing_deg},
       {"boxes", boxes},
       {"cylinders", cylinders},
       {"placed_beside_the_line", near_line},
       {"min_gap_to_line_of_sight_m", std::isfinite(min_gap) ? round3(min_gap) : -1.0}};
  p["variant"] = "clutter";
  return w;
}

/// Grid search: can the robot's centre go from start to goal, keeping `clearance_m` from every
/// obstacle and the bounds?
bool reachable(const sim::World& w, double clearance_m) {
  constexpr double kCell_m = 0.05;
  const auto& b = w.bounds_m;
  const int nx = static_cast<int>(std::ceil((b[1] - b[0]) / kCell_m));
  const int ny = static_cast<int>(std::ceil((b[3] - b[2]) / kCell_m));
  std::vector<core::Polygon2D> polys;
  for (const auto& o : w.obstacles)
    polys.push_back(o.polygon());
  const auto center = [&](int i, int j) {
    return Vec(b[0] + (i + 0.5) * kCell_m, b[2] + (j + 0.5) * kCell_m);
  };
  const auto free = [&](int i, int j) {
    const Vec c = center(i, j);
    if (c.x() - b[0] < clearance_m || b[1] - c.x() < clearance_m || c.y() - b[2] < clearance_m ||
        b[3] - c.y() < clearance_m)
      return false;
    for (const auto& poly : polys) {
      if (pointPolygonDistance(c, poly) < clearance_m)
        return false;
    }
    return true;
  };
  const auto cellOf = [&](double x, double y) {
    return std::make_pair(std::clamp(static_cast<int>((x - b[0]) / kCell_m), 0, nx - 1),
                          std::clamp(static_cast<int>((y - b[2]) / kCell_m), 0, ny - 1));
  };
  const auto [si, sj] = cellOf(w.start.x_m, w.start.y_m);
  const auto [gi, gj] = cellOf(w.goal.x_m, w.goal.y_m);
  std::vector<signed char> state(static_cast<std::size_t>(nx * ny), -1);  // -1 unknown
  const auto at = [&](int i, int j) -> signed char& {
    return state[static_cast<std::size_t>(j * nx + i)];
  };
  if (!free(si, sj) || !free(gi, gj))
    return false;
  std::deque<std::pair<int, int>> queue{{si, sj}};
  at(si, sj) = 2;  // visited
  while (!queue.empty()) {
    const auto [i, j] = queue.front();
    queue.pop_front();
    if (i == gi && j == gj)
      return true;
    for (const auto& [di, dj] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
      const int a = i + di, c = j + dj;
      if (a < 0 || c < 0 || a >= nx || c >= ny || at(a, c) != -1)
        continue;
      at(a, c) = free(a, c) ? 2 : 0;
      if (at(a, c) == 2)
        queue.emplace_back(a, c);
    }
  }
  return false;
}

}  // namespace

const std::vector<std::string>& suiteFamilies() {
  static const std::vector<std::string> kFamilies = {"doors", "people", "clutter"};
  return kFamilies;
}

std::string generatedWorldFileName(const std::string& family, std::uint64_t seed, int index) {
  return family + "-s" + std::to_string(seed) + "-t" + std::to_string(index) + ".yaml";
}

std::string checkGeneratedWorld(const sim::World& w, const core::RobotConfig& robot) {
  if (!w.has_goal)
    return "the world has no goal";
  sim::SimOptions so;
  so.render_camera = false;
  std::optional<sim::Simulator> sim_opt;
  try {
    sim_opt.emplace(w, robot, so);
  } catch (const std::exception& e) {
    return std::string("the simulator refuses it: ") + e.what();
  }
  sim::Simulator& sim = *sim_opt;
  const Vec goal(w.goal.x_m, w.goal.y_m);
  // 1. In the image, with a margin for the realistic noise's camera and joint errors.
  const auto px = sim.truePixelOf(goal);
  constexpr double kMargin_px = 20.0;
  if (!px || px->u < kMargin_px || px->v < kMargin_px ||
      px->u > robot.camera.width_px - 1 - kMargin_px ||
      px->v > robot.camera.height_px - 1 - kMargin_px)
    return "the goal is not in the camera image (20 px margin)";
  // Movers where they may be around the click.
  std::vector<std::pair<Vec, const sim::Mover*>> people;
  for (const auto& m : w.movers) {
    for (double t = 0.0; t <= kSettle_s + 0.5; t += 0.1)
      people.emplace_back(m.positionAt(t), &m);
  }
  // 2. Nothing between the camera and the goal (the ray from the optical centre).
  const Eigen::Isometry3d base_T_optical = sim.trueRig().baseToOptical(sim.trueJoints());
  const Vec cam_xy = core::transformPoint(w.start, Vec(base_T_optical.translation().head<2>()));
  const double cam_z = base_T_optical.translation().z();
  const double ray_len = (goal - cam_xy).norm();
  std::vector<core::Polygon2D> polys;
  for (const auto& o : w.obstacles)
    polys.push_back(o.polygon());
  for (double s = 0.0; s < ray_len - 0.05; s += 0.02) {
    const double f = s / ray_len;
    const Vec q = cam_xy + f * (goal - cam_xy);
    const double z = cam_z * (1.0 - f);
    for (std::size_t k = 0; k < polys.size(); ++k) {
      if (z < w.obstacles[k].height_m && core::pointInPolygon(polys[k], q))
        return "obstacle " + std::to_string(k) + " hides the goal from the camera";
    }
    for (const auto& [c, m] : people) {
      if (z < m->height_m && (q - c).norm() < m->radius_m)
        return "a person hides the goal from the camera at the click";
    }
  }
  // 3. The lidar beam toward the goal reaches it (else the click is refused: on_obstacle).
  const Vec lidar = core::transformPoint(w.start, Vec(robot.lidar.x_m, robot.lidar.y_m));
  for (std::size_t k = 0; k < polys.size(); ++k) {
    if (w.obstacles[k].height_m >= robot.lidar.z_m &&
        segmentPolygonDistance(lidar, goal, polys[k]) < 0.04)
      return "obstacle " + std::to_string(k) + " is on the lidar beam toward the goal";
  }
  for (const auto& [c, m] : people) {
    if (pointSegmentDistance(c, lidar, goal) < m->radius_m + 0.04)
      return "a person is on the lidar beam toward the goal at the click";
  }
  // 4. Free floor at the goal; the start clear of the people.
  const core::Polygon2D goal_fp = placedFootprint(robot, w.goal);
  for (std::size_t k = 0; k < polys.size(); ++k) {
    if (polygonDistance(goal_fp, polys[k]) < 0.3)
      return "the goal is within 0.3 m of obstacle " + std::to_string(k);
  }
  const auto& b = w.bounds_m;
  for (const Vec& q : goal_fp) {
    if (q.x() - b[0] < 0.3 || b[1] - q.x() < 0.3 || q.y() - b[2] < 0.3 || b[3] - q.y() < 0.3)
      return "the goal is within 0.3 m of the bounds";
  }
  const core::Polygon2D start_fp = placedFootprint(robot, w.start);
  for (const auto& m : w.movers) {
    if (pointPolygonDistance(m.path_m.front(), start_fp) < m.radius_m + 0.3)
      return "a person starts within 0.3 m of the robot";
  }
  // 5. A way to the goal.
  double half_width = 0.0;
  for (const Vec& q : robot.footprint_m)
    half_width = std::max(half_width, std::abs(q.y()));
  if (!reachable(w, half_width + 0.04))
    return "no way leads from the start to the goal";
  return "";
}

GeneratedWorld generateWorld(const std::string& family, std::uint64_t seed, int index,
                             const core::RobotConfig& robot) {
  const auto& families = suiteFamilies();
  const auto it = std::find(families.begin(), families.end(), family);
  if (it == families.end())
    throw std::invalid_argument("unknown suite '" + family + "' (doors, people, clutter or all)");
  if (index < 0)
    throw std::invalid_argument("the trial index must be >= 0");
  const auto family_id = static_cast<std::uint64_t>(it - families.begin()) + 1;
  std::string last_reason;
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    Draw d(mix(mix(seed, family_id), mix(static_cast<std::uint64_t>(index), attempt)));
    nlohmann::json params;
    sim::World w = family == "doors"    ? drawDoors(d, params)
                   : family == "people" ? drawPeople(d, params)
                                        : drawClutter(d, params, robot);
    GeneratedWorld g;
    g.family = family;
    g.seed = seed;
    g.index = index;
    g.params = params;
    g.attempts = attempt + 1;
    w.name = family + "-s" + std::to_string(seed) + "-t" + std::to_string(index);
    const std::string file = generatedWorldFileName(family, seed, index);
    g.yaml = sim::worldToYaml(
        w, {"Generated by clickgo-bench --suite " + family + " --seed " + std::to_string(seed) +
                ", trial " + std::to_string(index) + " (draw " + std::to_string(attempt + 1) + ")",
            "params: " + params.dump()});
    g.world = sim::loadWorldText(g.yaml, file);  // the loader's checks, as for a file
    last_reason = checkGeneratedWorld(g.world, robot);
    if (last_reason.empty())
      return g;
  }
  throw std::runtime_error("suite " + family + ": no valid world for trial " +
                           std::to_string(index) + " in " + std::to_string(kMaxAttempts) +
                           " draws (last: " + last_reason + ")");
}

}  // namespace clickgo::bench
