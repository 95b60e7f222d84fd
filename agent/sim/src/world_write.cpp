/// @file world_write.cpp
/// @brief Writes a world as a world file (generated worlds saved for replay with --world).

#include <iomanip>
#include <sstream>

#include "clickgo/sim/world.hpp"

namespace clickgo::sim {
namespace {

/// Shortest text that reads back as the same double.
std::string num(double v) {
  std::ostringstream os;
  os << std::setprecision(17) << v;
  const std::string exact = os.str();
  for (int p = 6; p < 17; ++p) {
    std::ostringstream shorter;
    shorter << std::setprecision(p) << v;
    if (std::stod(shorter.str()) == v) {
      return shorter.str();
    }
  }
  return exact;
}

std::string point(const Eigen::Vector2d& p) {
  return "[" + num(p.x()) + ", " + num(p.y()) + "]";
}

std::string pose(const core::Pose2D& p) {
  return "{x_m: " + num(p.x_m) + ", y_m: " + num(p.y_m) +
         ", yaw_deg: " + num(core::radToDeg(p.yaw_rad)) + "}";
}

/// YAML double-quoted string.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
    }
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::string worldToYaml(const World& w, const std::vector<std::string>& header) {
  std::ostringstream os;
  for (const std::string& line : header) {
    os << "# " << line << "\n";
  }
  os << "name: " << quoted(w.name) << "\n";
  const auto& b = w.bounds_m;
  os << "bounds_m: [" << num(b[0]) << ", " << num(b[1]) << ", " << num(b[2]) << ", " << num(b[3])
     << "]\n";
  if (!w.obstacles.empty()) {
    os << "obstacles:\n";
    for (const Obstacle& o : w.obstacles) {
      switch (o.type) {
        case Obstacle::Type::box:
          os << "  - {type: box, center_m: " << point(o.center_m) << ", size_m: " << point(o.size_m)
             << ", yaw_deg: " << num(o.yaw_deg);
          break;
        case Obstacle::Type::wall:
          os << "  - {type: wall, from_m: " << point(o.from_m) << ", to_m: " << point(o.to_m)
             << ", thickness_m: " << num(o.thickness_m);
          break;
        case Obstacle::Type::cylinder:
          os << "  - {type: cylinder, center_m: " << point(o.center_m)
             << ", radius_m: " << num(o.radius_m);
          break;
      }
      os << ", height_m: " << num(o.height_m) << "}\n";
    }
  }
  if (!w.movers.empty()) {
    os << "movers:\n";
    for (const Mover& m : w.movers) {
      os << "  - {radius_m: " << num(m.radius_m) << ", height_m: " << num(m.height_m)
         << ", speed_mps: " << num(m.speed_mps) << ", yields: " << (m.yields ? "true" : "false")
         << ", pause_s: " << num(m.pause_s) << ", path_m: [";
      for (std::size_t i = 0; i < m.path_m.size(); ++i) {
        os << (i ? ", " : "") << point(m.path_m[i]);
      }
      os << "]}\n";
    }
  }
  if (!w.floor_marks.empty()) {
    os << "floor_marks:\n";
    for (const FloorMark& f : w.floor_marks) {
      os << "  - {center_m: " << point(f.center_m) << ", size_m: " << point(f.size_m)
         << ", yaw_deg: " << num(f.yaw_deg) << ", color_rgb: [" << f.color_rgb[0] << ", "
         << f.color_rgb[1] << ", " << f.color_rgb[2] << "]}\n";
    }
  }
  os << "start: " << pose(w.start) << "\n";
  if (w.has_goal) {
    os << "goal: " << pose(w.goal) << "\n";
  }
  os << "timeout_s: " << num(w.timeout_s) << "\n";
  return os.str();
}

}  // namespace clickgo::sim
