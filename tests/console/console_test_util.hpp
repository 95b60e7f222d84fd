#pragma once
// A view-model on a manual clock, fed with the real Webot preset and a synthetic frame.

#include <QImage>
#include <string>

#include "clickgo/console/view_model.hpp"
#include "clickgo/core/robot_config.hpp"

namespace clickgo::console::test {

inline core::RobotConfig webot() {
  return core::loadRobotConfig(std::string(CLICKGO_TEST_RESOURCE_DIR) + "/robots/webot.yaml");
}

/// A frame of the robot's camera size: sky grey above, floor brown below.
inline ShownFrame makeFrame(const core::RobotConfig& robot, std::uint64_t id, double stamp_s,
                            const core::Pose2D& odom = {}) {
  ShownFrame f;
  f.meta.frame_id = id;
  f.meta.stamp_s = stamp_s;
  f.meta.width_px = robot.camera.width_px;
  f.meta.height_px = robot.camera.height_px;
  f.meta.joints_deg = robot.joints_deg;
  f.meta.odom_pose = odom;
  f.image = QImage(f.meta.width_px, f.meta.height_px, QImage::Format_RGB32);
  f.image.fill(QColor(150, 120, 90));
  f.receive_s = stamp_s;
  f.decoded_s = stamp_s;
  return f;
}

/// The GUID prefix the tests give the console's own robot participant.
inline const char* kSelf = "0102030405060708090a0b0c";
/// Another console's.
inline const char* kOther = "aaaaaaaaaaaaaaaaaaaaaaaa";

/// A navigation status with this console (kSelf) in control, or another one, or nobody.
inline transport::NavStatus statusWith(const std::string& controller_participant,
                                       const std::string& controller_id,
                                       core::NavState state = core::NavState::idle) {
  transport::NavStatus s;
  s.state = state;
  s.controller_participant = controller_participant;
  s.controller_id = controller_id;
  return s;
}
inline transport::NavStatus drivingStatus(core::NavState state = core::NavState::idle) {
  return statusWith(kSelf, "me@desk", state);
}

/// A view-model with a robot, a frame, an up link at t = 100 s, and this console in control.
struct Rig {
  double t_s = 100.0;
  core::RobotConfig robot = webot();
  ConsoleViewModel vm{[this] { return t_s; }};

  Rig() {
    vm.onConnected("webot-1");
    transport::RobotDescription d;
    d.robot_id = "webot-1";
    d.robot = robot;
    vm.onRobotDescription(d);
    vm.onHeartbeat(true, 0.004, 0.0);
    vm.onFrame(makeFrame(robot, 1, t_s));
    transport::Odometry o;
    o.stamp_s = t_s;
    vm.onOdometry(o);
    vm.setOwnParticipant("webot-1", kSelf);
    vm.onNavStatus(drivingStatus());
  }
  /// Moves time on, keeping the link and the video alive.
  void advance(double dt_s, bool keep_alive = true) {
    t_s += dt_s;
    if (keep_alive) {
      vm.onHeartbeat(false, 0, 0);
      vm.onFrame(makeFrame(robot, vm.frame().meta.frame_id + 1, t_s));
    }
    vm.tick();
  }
  core::Projector projector() const { return *vm.shownProjector(); }
  /// The frame pixel where a floor point (base frame) appears.
  core::Pixel pixelOf(double x_m, double y_m) const {
    return projector().floorToPixel({x_m, y_m}).pixel;
  }
  /// A scan of a straight wall across the robot's way at x = wall_x_m (base frame).
  transport::Scan wallScan(double wall_x_m) const {
    transport::Scan s;
    s.stamp_s = t_s;
    s.range_max_m = robot.lidar.range_max_m;
    s.sensor_pose = {robot.lidar.x_m, robot.lidar.y_m, core::degToRad(robot.lidar.yaw_deg)};
    for (int i = 0; i < 360; ++i) {
      const double a = core::degToRad(i - 180.0);
      s.angles_rad.push_back(static_cast<float>(a));
      const double c = std::cos(a);
      const double r = c > 0.05 ? (wall_x_m - robot.lidar.x_m) / c : 0.0;
      s.ranges_m.push_back(static_cast<float>(r > 0 && r < s.range_max_m ? r : 0.0));
    }
    return s;
  }
};

}  // namespace clickgo::console::test
