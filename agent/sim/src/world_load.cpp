/// @file world_load.cpp
/// @brief Reads and validates the world file of docs/CONTRACT.md §World file (keys and
/// defaults in world.hpp).

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <string>

#include "clickgo/core/robot_config.hpp"
#include "clickgo/core/yaml_file.hpp"
#include "clickgo/sim/world.hpp"

namespace clickgo::sim {
namespace {

using core::ConfigError;

/// A YAML map being read, with the key path it lives at (for messages).
class Reader {
 public:
  Reader(const std::string& file, YAML::Node node, std::string path)
      : file_(file), node_(std::move(node)), path_(std::move(path)) {}

  std::string key(const std::string& name) const {
    return path_.empty() ? name : path_ + "." + name;
  }
  [[noreturn]] void fail(const std::string& name, const std::string& what) const {
    throw ConfigError(file_, key(name), what);
  }
  bool has(const std::string& name) const { return static_cast<bool>(node_[name]); }
  YAML::Node child(const std::string& name) const { return node_[name]; }
  const std::string& file() const { return file_; }

  /// Refuses keys that are not in `allowed`.
  void onlyKeys(std::initializer_list<const char*> allowed) const {
    std::set<std::string> names;
    for (const char* a : allowed) {
      names.insert(a);
    }
    for (const auto& kv : node_) {
      std::string k;
      try {
        k = kv.first.as<std::string>();
      } catch (const YAML::Exception&) {
        throw ConfigError(file_, path_, "has a key that is not a string");
      }
      if (names.count(k) == 0) {
        fail(k, "unknown key");
      }
    }
  }

  double number(const std::string& name) const {
    const YAML::Node n = node_[name];
    if (!n) {
      fail(name, "missing (a number is required)");
    }
    return toNumber(n, key(name));
  }
  double number(const std::string& name, double fallback) const {
    return has(name) ? number(name) : fallback;
  }
  double positive(const std::string& name) const {
    const double v = number(name);
    if (v <= 0.0) {
      fail(name, "must be > 0, got " + std::to_string(v));
    }
    return v;
  }
  double positive(const std::string& name, double fallback) const {
    return has(name) ? positive(name) : fallback;
  }
  std::string text(const std::string& name) const {
    const YAML::Node n = node_[name];
    if (!n) {
      fail(name, "missing (a string is required)");
    }
    if (!n.IsScalar()) {
      fail(name, "must be a string");
    }
    return n.as<std::string>();
  }
  /// A list of exactly `count` numbers.
  std::vector<double> numbers(const std::string& name, std::size_t count) const {
    const YAML::Node n = node_[name];
    if (!n) {
      fail(name, "missing (a list of " + std::to_string(count) + " numbers is required)");
    }
    return numberList(n, key(name), count);
  }
  Eigen::Vector2d point(const std::string& name) const {
    const auto v = numbers(name, 2);
    return {v[0], v[1]};
  }

  double toNumber(const YAML::Node& n, const std::string& full_key) const {
    if (!n.IsScalar()) {
      throw ConfigError(file_, full_key, "must be a number");
    }
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      throw ConfigError(file_, full_key, "must be a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) {
      throw ConfigError(file_, full_key, "must be finite, got '" + n.Scalar() + "'");
    }
    return v;
  }
  std::vector<double> numberList(const YAML::Node& n, const std::string& full_key,
                                 std::size_t count) const {
    if (!n.IsSequence() || n.size() != count) {
      throw ConfigError(file_, full_key, "must be a list of " + std::to_string(count) + " numbers");
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < count; ++i) {
      out.push_back(toNumber(n[i], full_key + "[" + std::to_string(i) + "]"));
    }
    return out;
  }

 private:
  const std::string& file_;
  YAML::Node node_;
  std::string path_;
};

Reader mapAt(const Reader& parent, const YAML::Node& n, const std::string& key) {
  if (!n.IsMap()) {
    throw ConfigError(parent.file(), key, "must be a map");
  }
  return Reader(parent.file(), n, key);
}

/// The list under `name` (absent = empty), each element a map.
std::vector<Reader> listOfMaps(const Reader& root, const std::string& name) {
  std::vector<Reader> out;
  const YAML::Node n = root.child(name);
  if (!n || n.IsNull()) {
    return out;
  }
  if (!n.IsSequence()) {
    root.fail(name, "must be a list");
  }
  for (std::size_t i = 0; i < n.size(); ++i) {
    out.push_back(mapAt(root, n[i], name + "[" + std::to_string(i) + "]"));
  }
  return out;
}

Obstacle readObstacle(const Reader& r) {
  Obstacle o;
  const std::string type = r.text("type");
  if (type == "box") {
    r.onlyKeys({"type", "center_m", "size_m", "yaw_deg", "height_m"});
    o.type = Obstacle::Type::box;
    o.center_m = r.point("center_m");
    const auto size = r.numbers("size_m", 2);
    if (size[0] <= 0.0 || size[1] <= 0.0) {
      r.fail("size_m", "sizes must be > 0");
    }
    o.size_m = {size[0], size[1]};
    o.yaw_deg = r.number("yaw_deg", 0.0);
  } else if (type == "wall") {
    r.onlyKeys({"type", "from_m", "to_m", "thickness_m", "height_m"});
    o.type = Obstacle::Type::wall;
    o.from_m = r.point("from_m");
    o.to_m = r.point("to_m");
    if ((o.to_m - o.from_m).norm() < 1e-6) {
      r.fail("to_m", "must differ from from_m");
    }
    o.thickness_m = r.positive("thickness_m", 0.1);
  } else if (type == "cylinder") {
    r.onlyKeys({"type", "center_m", "radius_m", "height_m"});
    o.type = Obstacle::Type::cylinder;
    o.center_m = r.point("center_m");
    o.radius_m = r.positive("radius_m");
  } else {
    r.fail("type", "unknown obstacle type '" + type + "' (box, wall or cylinder)");
  }
  o.height_m = r.positive("height_m");
  return o;
}

Mover readMover(const Reader& r) {
  r.onlyKeys({"radius_m", "height_m", "speed_mps", "path_m", "yields", "pause_s"});
  Mover m;
  m.radius_m = r.positive("radius_m", 0.25);
  m.height_m = r.positive("height_m", 1.7);
  m.speed_mps = r.number("speed_mps");
  if (m.speed_mps < 0.0) {
    r.fail("speed_mps", "must be >= 0");
  }
  if (r.has("yields")) {
    const YAML::Node y = r.child("yields");
    const std::string v = y.IsScalar() ? y.Scalar() : std::string();
    if (v == "true") {
      m.yields = true;
    } else if (v == "false") {
      m.yields = false;
    } else {
      r.fail("yields", "must be true or false (true: the person slows and stops for the robot)");
    }
  }
  m.pause_s = r.number("pause_s", 0.0);
  if (m.pause_s < 0.0) {
    r.fail("pause_s", "must be >= 0");
  }
  const YAML::Node path = r.child("path_m");
  if (!path) {
    r.fail("path_m", "missing (a list of at least 2 points is required)");
  }
  if (!path.IsSequence() || path.size() < 2) {
    r.fail("path_m", "must be a list of at least 2 points");
  }
  for (std::size_t i = 0; i < path.size(); ++i) {
    const auto v = r.numberList(path[i], r.key("path_m") + "[" + std::to_string(i) + "]", 2);
    m.path_m.emplace_back(v[0], v[1]);
  }
  return m;
}

FloorMark readMark(const Reader& r) {
  r.onlyKeys({"center_m", "size_m", "yaw_deg", "color_rgb"});
  FloorMark f;
  f.center_m = r.point("center_m");
  if (r.has("size_m")) {
    const auto size = r.numbers("size_m", 2);
    if (size[0] <= 0.0 || size[1] <= 0.0) {
      r.fail("size_m", "sizes must be > 0");
    }
    f.size_m = {size[0], size[1]};
  }
  f.yaw_deg = r.number("yaw_deg", 0.0);
  if (r.has("color_rgb")) {
    const auto c = r.numbers("color_rgb", 3);
    for (int i = 0; i < 3; ++i) {
      if (c[i] < 0.0 || c[i] > 255.0 || c[i] != std::floor(c[i])) {
        r.fail("color_rgb", "components must be integers 0..255");
      }
      f.color_rgb[i] = static_cast<int>(c[i]);
    }
  }
  return f;
}

core::Pose2D readPose(const Reader& root, const std::string& name, const World& w) {
  const Reader r = mapAt(root, root.child(name), name);
  r.onlyKeys({"x_m", "y_m", "yaw_deg"});
  core::Pose2D p;
  p.x_m = r.number("x_m");
  p.y_m = r.number("y_m");
  p.yaw_rad = core::degToRad(r.number("yaw_deg", 0.0));
  const auto& b = w.bounds_m;
  if (p.x_m <= b[0] || p.x_m >= b[1] || p.y_m <= b[2] || p.y_m >= b[3]) {
    root.fail(name, "must lie inside bounds_m");
  }
  return p;
}

}  // namespace

namespace {

World parseWorld(const YAML::Node& doc, const std::string& path) {
  if (!doc.IsMap()) {
    throw ConfigError(path, "", "the world file must be a YAML map");
  }
  const Reader root(path, doc, "");
  root.onlyKeys(
      {"name", "bounds_m", "obstacles", "movers", "floor_marks", "start", "goal", "timeout_s"});

  World w;
  w.file = path;
  w.name = root.has("name") ? root.text("name") : std::filesystem::path(path).stem().string();
  const auto b = root.numbers("bounds_m", 4);
  if (b[0] >= b[1]) {
    root.fail("bounds_m", "x_min must be < x_max");
  }
  if (b[2] >= b[3]) {
    root.fail("bounds_m", "y_min must be < y_max");
  }
  w.bounds_m = {b[0], b[1], b[2], b[3]};
  for (const Reader& r : listOfMaps(root, "obstacles")) {
    w.obstacles.push_back(readObstacle(r));
  }
  for (const Reader& r : listOfMaps(root, "movers")) {
    w.movers.push_back(readMover(r));
  }
  for (const Reader& r : listOfMaps(root, "floor_marks")) {
    w.floor_marks.push_back(readMark(r));
  }
  if (!root.has("start")) {
    root.fail("start", "missing (a map {x_m, y_m, yaw_deg} is required)");
  }
  w.start = readPose(root, "start", w);
  if (root.has("goal")) {
    w.goal = readPose(root, "goal", w);
    w.has_goal = true;
  }
  w.timeout_s = root.positive("timeout_s", 60.0);
  return w;
}

}  // namespace

World loadWorld(const std::string& path) {
  // unreadable, syntax (line, column), empty: core's messages
  return parseWorld(core::loadYamlFile(path), path);
}

World loadWorldText(const std::string& yaml_text, const std::string& source) {
  YAML::Node doc;
  try {
    doc = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source, "",
                      "YAML syntax error at line " + std::to_string(e.mark.line + 1) + ", column " +
                          std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (!doc || doc.IsNull()) {
    throw ConfigError(source, "", "the world is empty");
  }
  return parseWorld(doc, source);
}
}  // namespace clickgo::sim
