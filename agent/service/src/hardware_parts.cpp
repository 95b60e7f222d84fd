#include "hardware_parts.hpp"

#include <stdexcept>

#include "clickgo/hw/opencv_camera.hpp"
#include "clickgo/hw/rplidar_source.hpp"
#include "clickgo/ros2/drivers.hpp"
#include "clickgo/ros2/participant.hpp"

namespace clickgo::service::detail {

namespace {

core::Pose2D lidarPose(const core::RobotConfig& r) {
  return {r.lidar.x_m, r.lidar.y_m, r.lidar.yaw_deg * 3.14159265358979323846 / 180.0};
}

/// The position controller's joints in the robot file's chain order (base to camera), the
/// order a ros2_control forward command controller is usually configured in.
std::vector<std::string> jointOrder(const core::RobotConfig& r) {
  std::vector<std::string> names;
  for (const auto& row : r.chain) {
    if (row.joint) {
      names.push_back(*row.joint);
    }
  }
  return names;
}

}  // namespace

hardware::HardwareParts makeHardwareParts(const core::HardwareConfig& c,
                                          const core::RobotConfig& robot,
                                          const AgentOptions& options) {
  hardware::HardwareParts parts;
  std::shared_ptr<ros2::Ros2Participant> participant;
  if (c.usesRos2()) {
    ros2::Ros2Options o;
    o.domain_id = c.ros2.domain;
    o.namespace_ = c.ros2.namespace_;
    o.loopback_only = options.loopback_only;
    o.participant_name = "clickgo_agent";
    participant = std::make_shared<ros2::Ros2Participant>(o);
    parts.owner = participant;
  }
  parts.base = std::make_unique<ros2::Ros2Base>(*participant, c.base.cmd_vel, c.base.odom);
  if (c.lidar.type == "ros2") {
    parts.lidar = std::make_unique<ros2::Ros2Lidar>(*participant, lidarPose(robot),
                                                    robot.lidar.z_m, c.lidar.topic);
  } else {
    hw::RplidarOptions o;
    o.port = c.lidar.port;
    o.baud = c.lidar.baud;
    o.sensor_pose = lidarPose(robot);
    o.sensor_z_m = robot.lidar.z_m;
    o.range_max_m = robot.lidar.range_max_m;
    auto lidar = std::make_unique<hw::RplidarSource>(o);
    try {
      lidar->start();
    } catch (const std::exception& e) {
      throw std::runtime_error("lidar: " + std::string(e.what()));
    }
    parts.lidar = std::move(lidar);
  }
  if (c.camera.type == "ros2") {
    const ros2::CameraFormat format =
        c.camera.format.empty() ? ros2::CameraFormat::automatic
                                : ros2::parseCameraFormat(c.camera.format);
    parts.camera = std::make_unique<ros2::Ros2Camera>(*participant, c.camera.topic, format);
  } else {
    hw::OpenCvCameraOptions o;
    o.source = c.camera.source;
    o.width_px = c.camera.width_px;
    o.height_px = c.camera.height_px;
    o.fps = c.camera.fps;
    o.calibration = robot.camera;
    auto camera = std::make_unique<hw::OpenCvCamera>(o);
    try {
      camera->open();
    } catch (const std::exception& e) {
      throw std::runtime_error("camera: " + std::string(e.what()));
    }
    parts.camera = std::move(camera);
  }
  if (c.joints.type == "ros2") {
    parts.joints = std::make_unique<ros2::Ros2Joints>(*participant, jointOrder(robot),
                                                      c.joints.state, c.joints.command);
  } else {
    parts.joints = std::make_unique<hardware::FixedJoints>(robot.joints_deg);
  }
  return parts;
}

}  // namespace clickgo::service::detail
