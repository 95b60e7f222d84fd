#include "clickgo/core/hardware_config.hpp"

#include <algorithm>
#include <set>
#include <vector>

#include "yaml_reader.hpp"

namespace clickgo::core {

using detail::Field;

namespace {

/// Refuses keys of `f` other than `allowed` (a misspelt key would silently do nothing).
void onlyKeys(const Field& f, const std::vector<std::string>& allowed) {
  for (const auto& k : f.mapKeys()) {
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      f.optional(k).fail("unknown key (allowed here: " + [&] {
        std::string s;
        for (const auto& a : allowed) {
          s += (s.empty() ? "" : ", ") + a;
        }
        return s;
      }() + ")");
    }
  }
}

std::string oneOf(const Field& f, const std::vector<std::string>& values) {
  const std::string v = f.asString();
  if (std::find(values.begin(), values.end(), v) == values.end()) {
    std::string s;
    for (const auto& a : values) {
      s += (s.empty() ? "" : " or ") + a;
    }
    f.fail("must be " + s + ", got '" + v + "'");
  }
  return v;
}

/// A ROS 2 topic or namespace name: [A-Za-z0-9_/~] and not empty (namespace may be empty).
std::string rosName(const Field& f, bool may_be_empty) {
  const std::string v = f.asString();
  if (v.empty() && !may_be_empty) {
    f.fail("must not be empty");
  }
  for (const char c : v) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '/';
    if (!ok) {
      f.fail("'" + v + "' has a character outside [A-Za-z0-9_/]");
    }
  }
  if (v.find("//") != std::string::npos) {
    f.fail("'" + v + "' has an empty name between slashes");
  }
  return v;
}

std::string optionalRosName(const Field& parent, const char* key, std::string fallback) {
  const Field f = parent.optional(key);
  return f.present() ? rosName(f, false) : fallback;
}

}  // namespace

HardwareConfig loadHardwareConfig(const std::string& path) {
  const Field root = detail::rootOf(path);
  onlyKeys(root, {"base", "lidar", "camera", "joints", "ros2"});
  HardwareConfig h;

  const Field base = root.required("base");
  base.expectMap();
  onlyKeys(base, {"type", "cmd_vel", "odom"});
  h.base.type = oneOf(base.required("type"), {"ros2"});
  h.base.cmd_vel = optionalRosName(base, "cmd_vel", h.base.cmd_vel);
  h.base.odom = optionalRosName(base, "odom", h.base.odom);

  const Field lidar = root.required("lidar");
  lidar.expectMap();
  h.lidar.type = oneOf(lidar.required("type"), {"rplidar", "ros2"});
  if (h.lidar.type == "rplidar") {
    onlyKeys(lidar, {"type", "port", "baud"});
    h.lidar.port = lidar.required("port").asString();
    if (h.lidar.port.empty()) {
      lidar.required("port").fail("must name the serial port (e.g. /dev/ttyUSB0)");
    }
    const Field baud = lidar.optional("baud");
    if (baud.present()) {
      h.lidar.baud = baud.asInt();
      static const std::set<int> kBauds{115200, 256000, 1000000};
      if (kBauds.count(h.lidar.baud) == 0) {
        baud.fail("must be 115200, 256000 or 1000000 (the RPLidar models' rates), got " +
                  std::to_string(h.lidar.baud));
      }
    }
  } else {
    onlyKeys(lidar, {"type", "topic"});
    h.lidar.topic = optionalRosName(lidar, "topic", h.lidar.topic);
  }

  const Field camera = root.required("camera");
  camera.expectMap();
  h.camera.type = oneOf(camera.required("type"), {"opencv", "ros2"});
  if (h.camera.type == "opencv") {
    onlyKeys(camera, {"type", "source", "width", "height", "fps"});
    h.camera.source = camera.required("source").asString();
    if (h.camera.source.empty()) {
      camera.required("source").fail("must name a device, a file, a URL or a pipeline");
    }
    for (auto [key, out] : {std::pair{"width", &h.camera.width_px},
                            std::pair{"height", &h.camera.height_px}}) {
      const Field f = camera.optional(key);
      if (f.present()) {
        *out = f.asInt();
        if (*out <= 0 || *out > 16384) {
          f.fail("must be a size in pixels (1..16384), got " + std::to_string(*out));
        }
      }
    }
    const Field fps = camera.optional("fps");
    if (fps.present()) {
      h.camera.fps = fps.asDouble();
      if (!(h.camera.fps > 0.0 && h.camera.fps <= 240.0)) {
        fps.fail("must be in (0, 240]");
      }
    }
  } else {
    onlyKeys(camera, {"type", "topic", "format"});
    h.camera.topic = optionalRosName(camera, "topic", h.camera.topic);
    const Field format = camera.optional("format");
    if (format.present()) {
      h.camera.format = oneOf(format, {"compressed", "raw"});
    }
  }

  const Field joints = root.optional("joints");
  if (joints.present()) {
    joints.expectMap();
    h.joints.type = oneOf(joints.required("type"), {"fixed", "ros2"});
    if (h.joints.type == "fixed") {
      onlyKeys(joints, {"type"});
    } else {
      onlyKeys(joints, {"type", "state", "command"});
      h.joints.state = optionalRosName(joints, "state", h.joints.state);
      h.joints.command = rosName(joints.required("command"), false);
    }
  }

  const Field ros2 = root.optional("ros2");
  if (ros2.present()) {
    ros2.expectMap();
    onlyKeys(ros2, {"domain", "namespace"});
    const Field domain = ros2.optional("domain");
    if (domain.present()) {
      h.ros2.domain = domain.asInt();
      if (h.ros2.domain < 0 || h.ros2.domain > 232) {
        domain.fail("must be a DDS domain id 0..232, got " + std::to_string(h.ros2.domain));
      }
    }
    const Field ns = ros2.optional("namespace");
    if (ns.present()) {
      h.ros2.namespace_ = rosName(ns, true);
    }
  }
  return h;
}

}  // namespace clickgo::core
