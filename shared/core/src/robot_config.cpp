#include "clickgo/core/robot_config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "yaml_reader.hpp"

namespace clickgo::core {

using detail::Field;

namespace {

std::string joinWhat(const std::string& file, const std::string& key, const std::string& what) {
  std::string s = file;
  if (!key.empty()) {
    s += ": " + key;
  }
  return s + ": " + what;
}

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

double positive(const Field& f) {
  const double v = f.asDouble();
  if (!(v > 0.0)) {
    f.fail("must be > 0, got " + num(v));
  }
  return v;
}

/// {rows, cols, data}: checks rows*cols == data size and the expected shape.
std::vector<double> readMatrix(const Field& f, int rows, int cols, bool allow_transposed) {
  f.expectMap();
  const int r = f.required("rows").asInt();
  const int c = f.required("cols").asInt();
  const Field data = f.required("data");
  data.expectSequence();
  if (r <= 0 || c <= 0) {
    f.fail("rows and cols must be > 0, got " + std::to_string(r) + "x" + std::to_string(c));
  }
  if (static_cast<size_t>(r) * static_cast<size_t>(c) != data.size()) {
    data.fail("has " + std::to_string(data.size()) + " values but rows x cols is " +
              std::to_string(r) + "x" + std::to_string(c));
  }
  const bool shape_ok = (r == rows && c == cols) || (allow_transposed && r == cols && c == rows);
  if (!shape_ok) {
    f.fail("must be a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix, got " +
           std::to_string(r) + "x" + std::to_string(c));
  }
  std::vector<double> values;
  for (size_t i = 0; i < data.size(); ++i) {
    values.push_back(data.at(i).asDouble());
  }
  f.refuseUnknownKeys({"rows", "cols", "data"});
  return values;
}

double signedArea(const Polygon2D& p) {
  double a = 0.0;
  for (size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) {
    a += p[j].x() * p[i].y() - p[i].x() * p[j].y();
  }
  return 0.5 * a;
}

bool segmentsCross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                   const Eigen::Vector2d& d) {
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
    return (p.x() - o.x()) * (q.y() - o.y()) - (p.y() - o.y()) * (q.x() - o.x());
  };
  const double d1 = cross(c, d, a);
  const double d2 = cross(c, d, b);
  const double d3 = cross(a, b, c);
  const double d4 = cross(a, b, d);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

Polygon2D readFootprint(const Field& f) {
  f.expectSequence();
  if (f.size() < 3) {
    f.fail("needs at least 3 vertices [x, y], got " + std::to_string(f.size()));
  }
  Polygon2D poly;
  for (size_t i = 0; i < f.size(); ++i) {
    const Field v = f.at(i);
    v.expectSequence();
    if (v.size() != 2) {
      v.fail("must be a vertex [x, y] of 2 numbers, got " + std::to_string(v.size()));
    }
    poly.emplace_back(v.at(0).asDouble(), v.at(1).asDouble());
  }
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      if (!adjacent && segmentsCross(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n])) {
        f.fail("edges " + std::to_string(i) + " and " + std::to_string(j) +
               " cross: the footprint must be a simple polygon");
      }
    }
  }
  const double area = signedArea(poly);
  if (!(std::abs(area) > 1e-6)) {
    f.fail("has no area (vertices on a line or repeated)");
  }
  if (area < 0.0) {  // clockwise: fixable, store it counter-clockwise
    std::reverse(poly.begin(), poly.end());
  }
  return poly;
}

std::vector<DhRow> readChain(const Field& f) {
  f.expectSequence();
  if (f.size() == 0) {
    f.fail("needs at least one row");
  }
  std::vector<DhRow> rows;
  std::set<std::string> names;
  for (size_t i = 0; i < f.size(); ++i) {
    const Field r = f.at(i);
    r.expectMap();
    DhRow row;
    const Field joint = r.optional("joint");
    if (joint.present()) {
      const std::string name = joint.asString();
      if (name.empty()) {
        joint.fail("must be a joint name");
      }
      if (!names.insert(name).second) {
        joint.fail("joint '" + name + "' appears twice in the chain");
      }
      row.joint = name;
    }
    row.theta_deg = r.required("theta_deg").asDouble();
    row.d_m = r.required("d_m").asDouble();
    row.a_m = r.required("a_m").asDouble();
    row.alpha_deg = r.required("alpha_deg").asDouble();
    r.refuseUnknownKeys({"joint", "theta_deg", "d_m", "a_m", "alpha_deg"});
    rows.push_back(row);
  }
  return rows;
}

OpticalAxes readOpticalAxes(const Field& f) {
  f.expectSequence();
  if (f.size() != 3) {
    f.fail("must list 3 signed axes like [\"-z\", \"-x\", \"+y\"], got " +
           std::to_string(f.size()));
  }
  OpticalAxes axes;
  for (size_t i = 0; i < 3; ++i) {
    axes[i] = f.at(i).asString();
  }
  try {
    (void)opticalRotation(axes);
  } catch (const std::invalid_argument& e) {
    f.fail(e.what());
  }
  return axes;
}

void checkJointName(const Field& f, const std::string& name,
                    const std::vector<std::string>& known) {
  if (std::find(known.begin(), known.end(), name) == known.end()) {
    std::string list;
    for (const auto& k : known) {
      list += (list.empty() ? "" : ", ") + k;
    }
    f.fail("unknown joint '" + name + "' (the chain has: " + (list.empty() ? "none" : list) + ")");
  }
}

}  // namespace

ConfigError::ConfigError(std::string file, std::string key, const std::string& what)
    : std::runtime_error(joinWhat(file, key, what)), file_(std::move(file)), key_(std::move(key)) {}

CameraIntrinsics loadCameraInfo(const std::string& path) {
  const Field root = detail::rootOf(path);
  CameraIntrinsics k;
  const Field width = root.required("image_width");
  k.width_px = width.asInt();
  if (k.width_px <= 0) {
    width.fail("must be > 0, got " + std::to_string(k.width_px));
  }
  const Field height = root.required("image_height");
  k.height_px = height.asInt();
  if (k.height_px <= 0) {
    height.fail("must be > 0, got " + std::to_string(k.height_px));
  }
  k.camera_name = root.required("camera_name").asString();

  const Field cm = root.required("camera_matrix");
  const std::vector<double> m = readMatrix(cm, 3, 3, false);
  const Field cm_data = cm.required("data");
  k.fx = m[0];
  k.fy = m[4];
  k.cx = m[2];
  k.cy = m[5];
  if (!(k.fx > 0.0)) {
    cm_data.at(0).fail("fx must be > 0, got " + num(k.fx));
  }
  if (!(k.fy > 0.0)) {
    cm_data.at(4).fail("fy must be > 0, got " + num(k.fy));
  }
  if (std::abs(m[1]) > 1e-9 * k.fx) {
    cm_data.at(1).fail("skew must be 0 (not supported by the plumb_bob model), got " + num(m[1]));
  }
  if (std::abs(m[3]) > 1e-12 || std::abs(m[6]) > 1e-12 || std::abs(m[7]) > 1e-12 ||
      std::abs(m[8] - 1.0) > 1e-9) {
    cm.fail("must be [fx 0 cx; 0 fy cy; 0 0 1]");
  }

  const Field model = root.required("distortion_model");
  const std::string model_name = model.asString();
  if (model_name != "plumb_bob") {
    model.fail("unsupported distortion model '" + model_name + "' (only plumb_bob)");
  }
  const std::vector<double> d = readMatrix(root.required("distortion_coefficients"), 1, 5, true);
  std::copy(d.begin(), d.end(), k.distortion.begin());

  const Field rect = root.optional("rectification_matrix");
  if (rect.present()) {
    (void)readMatrix(rect, 3, 3, false);
  }
  const Field proj = root.optional("projection_matrix");
  if (proj.present()) {
    (void)readMatrix(proj, 3, 4, false);
  }
  root.refuseUnknownKeys({"image_width", "image_height", "camera_name", "camera_matrix",
                          "distortion_model", "distortion_coefficients", "rectification_matrix",
                          "projection_matrix"});
  return k;
}

RobotConfig loadRobotConfig(const std::string& path) {
  const Field root = detail::rootOf(path);
  RobotConfig cfg;

  const Field robot = root.required("robot");
  robot.expectMap();
  cfg.name = robot.required("name").asString();
  if (cfg.name.empty()) {
    robot.required("name").fail("must not be empty");
  }
  cfg.footprint_m = readFootprint(robot.required("footprint_m"));
  cfg.max_speed_mps = positive(robot.required("max_speed_mps"));
  cfg.max_turn_rate_dps = positive(robot.required("max_turn_rate_dps"));
  cfg.max_accel_mps2 = positive(robot.required("max_accel_mps2"));

  const Field camera = root.required("camera");
  camera.expectMap();
  const Field calibration = camera.required("calibration");
  const std::string calib_name = calibration.asString();
  namespace fs = std::filesystem;
  fs::path calib_path(calib_name);
  if (calib_path.is_relative()) {
    calib_path = fs::absolute(fs::path(path)).parent_path() / calib_path;
  }
  calib_path = calib_path.lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(calib_path, ec)) {
    calibration.fail("calibration file '" + calib_path.string() + "' does not exist");
  }
  cfg.calibration_file = calib_path.string();
  cfg.camera = loadCameraInfo(cfg.calibration_file);

  cfg.chain = readChain(camera.required("chain"));
  cfg.optical_axes = readOpticalAxes(camera.required("optical_axes"));
  const std::vector<std::string> joints = KinematicChain(cfg.chain).jointNames();

  // Limits first, then the default joint values within them. Every chain joint needs both;
  // a name that is not a chain joint is refused.
  const Field limits = camera.required("joint_limits_deg");
  for (const auto& name : limits.mapKeys()) {
    checkJointName(limits.required(name), name, joints);
  }
  for (const auto& j : joints) {
    const Field lim = limits.required(j);
    lim.expectSequence();
    if (lim.size() != 2) {
      lim.fail("must be [min, max], got " + std::to_string(lim.size()) + " values");
    }
    const double lo = lim.at(0).asDouble();
    const double hi = lim.at(1).asDouble();
    if (!(lo <= hi)) {
      lim.fail("min " + num(lo) + " is greater than max " + num(hi));
    }
    cfg.joint_limits_deg[j] = {lo, hi};
  }
  const Field defaults = camera.required("joints_deg");
  for (const auto& name : defaults.mapKeys()) {
    checkJointName(defaults.required(name), name, joints);
  }
  for (const auto& j : joints) {
    const Field v = defaults.required(j);
    const double q = v.asDouble();
    const auto [lo, hi] = cfg.joint_limits_deg[j];
    if (q < lo || q > hi) {
      v.fail("default " + num(q) + " deg is outside the joint limits [" + num(lo) + ", " + num(hi) +
             "]");
    }
    cfg.joints_deg[j] = q;
  }

  const Field projection = root.required("projection");
  projection.expectMap();
  cfg.max_range_m = positive(projection.required("max_range_m"));

  const Field lidar = root.required("lidar");
  lidar.expectMap();
  const Field pose = lidar.required("pose");
  pose.expectMap();
  cfg.lidar.x_m = pose.required("x_m").asDouble();
  cfg.lidar.y_m = pose.required("y_m").asDouble();
  cfg.lidar.z_m = pose.required("z_m").asDouble();
  cfg.lidar.yaw_deg = pose.required("yaw_deg").asDouble();
  cfg.lidar.range_max_m = positive(lidar.required("range_max_m"));
  const Field beams = lidar.required("beams");
  cfg.lidar.beams = beams.asInt();
  if (cfg.lidar.beams <= 0) {
    beams.fail("must be > 0, got " + std::to_string(cfg.lidar.beams));
  }
  // Every required key was read; anything else is refused (not ignored) by name.
  root.refuseUnknownKeys({"robot", "camera", "projection", "lidar"});
  robot.refuseUnknownKeys(
      {"name", "footprint_m", "max_speed_mps", "max_turn_rate_dps", "max_accel_mps2"});
  camera.refuseUnknownKeys(
      {"calibration", "chain", "optical_axes", "joints_deg", "joint_limits_deg"});
  projection.refuseUnknownKeys({"max_range_m"});
  lidar.refuseUnknownKeys({"pose", "range_max_m", "beams"});
  pose.refuseUnknownKeys({"x_m", "y_m", "z_m", "yaw_deg"});
  return cfg;
}

CameraRig RobotConfig::rig() const {
  return CameraRig(KinematicChain(chain), optical_axes, CameraModel(camera));
}

JointValues RobotConfig::clampJoints(const JointValues& joints) const {
  JointValues out;
  for (const auto& [joint, q] : joints) {
    const auto it = joint_limits_deg.find(joint);
    if (it == joint_limits_deg.end()) {
      throw std::invalid_argument("unknown joint '" + joint + "'");
    }
    const auto def = joints_deg.find(joint);
    out[joint] = std::isfinite(q) ? std::clamp(q, it->second.first, it->second.second)
                                  : (def != joints_deg.end() ? def->second : 0.0);
  }
  return out;
}

}  // namespace clickgo::core
