#pragma once
/// @file hardware_config.hpp
/// @brief The hardware file (`clickgo-agent --hardware FILE`): where each stream of a real
/// robot comes from. The robot file still gives the geometry, limits, camera model and the
/// lidar's mounting pose; this file only names the sources.
///
/// ```yaml
/// base:   {type: ros2, cmd_vel: cmd_vel, odom: odom}          # any ROS 2 base
/// lidar:  {type: rplidar, port: /dev/ttyUSB0, baud: 115200}   # or {type: ros2, topic: scan}
/// camera: {type: opencv, source: /dev/video0, width: 640, height: 480, fps: 30}
///         # or {type: ros2, topic: image_raw/compressed, format: compressed|raw}
/// joints: {type: fixed}      # or {type: ros2, state: joint_states, command: NAME}
/// ros2:   {domain: 0, namespace: ""}
/// ```
/// Every key is checked: a missing, mistyped or unknown key, or a type that needs what it
/// lacks, is refused with ConfigError naming the file and the dotted key.

#include <string>

namespace clickgo::core {

struct HardwareConfig {
  struct Base {
    std::string type = "ros2";  ///< ros2
    std::string cmd_vel = "cmd_vel";
    std::string odom = "odom";
  } base;
  struct Lidar {
    std::string type;  ///< rplidar | ros2
    std::string port;  ///< rplidar
    int baud = 115200;
    std::string topic = "scan";  ///< ros2
  } lidar;
  struct Camera {
    std::string type;    ///< opencv | ros2
    std::string source;  ///< opencv: device, file, URL or GStreamer pipeline
    int width_px = 0;    ///< opencv: requested size (0 = the device's default)
    int height_px = 0;
    double fps = 30.0;
    std::string topic = "image_raw/compressed";  ///< ros2
    std::string format;  ///< ros2: compressed | raw; empty = from the topic name
  } camera;
  struct Joints {
    std::string type = "fixed";  ///< fixed | ros2
    std::string state = "joint_states";
    std::string command;  ///< ros2: the position controller's command topic
  } joints;
  struct Ros2 {
    int domain = 0;
    std::string namespace_;
  } ros2;
  /// True when any part is type ros2 (the agent then joins the ROS 2 domain).
  bool usesRos2() const {
    return base.type == "ros2" || lidar.type == "ros2" || camera.type == "ros2" ||
           joints.type == "ros2";
  }
};

/// @brief Reads and validates a hardware file. Throws ConfigError (file and key).
HardwareConfig loadHardwareConfig(const std::string& path);

}  // namespace clickgo::core
