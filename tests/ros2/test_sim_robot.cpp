/// @file test_sim_robot.cpp
/// @brief The whole chain: Ros2SimRobot in-process, read by Ros2Base, Ros2Lidar, Ros2Camera
/// and Ros2Joints on a participant of their own, as a ROS 2 robot would be.

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "clickgo/ros2/drivers.hpp"
#include "clickgo/ros2/sim_robot.hpp"
#include "ros2_test_util.hpp"

using namespace clickgo;
using namespace clickgo::ros2;
using namespace clickgo::ros2::test;

namespace {

Ros2SimRobotOptions robotOptions(const Ros2Options& ros2) {
  Ros2SimRobotOptions o;
  o.robot_file = kRobotFile;
  o.world_file = kWorldFile;
  o.ros2 = ros2;
  return o;
}

}  // namespace

TEST(Ros2SimRobot, ServesOdometryScansFramesAndObeysCmdVel) {
  const Ros2Options o = options(6, "simrobot");
  Ros2SimRobot robot(robotOptions(o));
  Ros2Participant participant(o);
  Ros2Base base(participant);
  const auto& lidar_cfg = robot.robot().lidar;
  Ros2Lidar lidar(participant, {lidar_cfg.x_m, lidar_cfg.y_m, lidar_cfg.yaw_deg * M_PI / 180.0},
                  lidar_cfg.z_m);
  Ros2Camera camera(participant);  // image_raw/compressed

  // Odometry at about 50 Hz (generous bounds: this is not a timing test).
  ASSERT_TRUE(waitFor([&] { return base.odometryStats().samples >= 75; }, 30.0));
  const auto odom_stats = base.odometryStats();
  EXPECT_GT(odom_stats.rate_hz, 25.0);
  EXPECT_LT(odom_stats.rate_hz, 100.0);
  const auto first = base.latestOdometry();
  ASSERT_TRUE(first.has_value());
  EXPECT_NEAR(first->stamp_s, *odom_stats.last_local_s, 5.0);  // system-clock stamps
  EXPECT_NEAR(first->pose.x_m, 0.0, 1e-6);  // at rest at the odometry origin

  std::optional<agent::LidarScan> scan;
  ASSERT_TRUE(waitFor([&] { return (scan = lidar.takeScan()).has_value(); }, 30.0));
  EXPECT_EQ(scan->ranges_m.size(), static_cast<std::size_t>(lidar_cfg.beams));
  EXPECT_NEAR(scan->range_max_m, lidar_cfg.range_max_m, 1e-6);
  EXPECT_NEAR(scan->sensor_pose.x_m, lidar_cfg.x_m, 1e-12);
  std::size_t returns = 0;
  for (std::size_t i = 0; i < scan->ranges_m.size(); ++i) {
    returns += scan->isReturn(i) ? 1 : 0;
  }
  EXPECT_GT(returns, 0u);  // the room's walls are within range

  std::optional<agent::CameraFrame> frame;
  ASSERT_TRUE(waitFor([&] { return (frame = camera.takeFrame()).has_value(); }, 30.0));
  EXPECT_EQ(frame->bgr.cols, robot.robot().camera.width_px);
  EXPECT_EQ(frame->bgr.rows, robot.robot().camera.height_px);
  EXPECT_EQ(frame->bgr.type(), CV_8UC3);
  EXPECT_GT(cv::norm(frame->bgr, cv::NORM_L1), 0.0);  // not a black image

  // A forward command moves the simulated robot forward.
  const core::Pose2D start = robot.truePose();
  ASSERT_TRUE(waitFor([&] { return base.matchedCommandReaders() >= 1; }));
  ASSERT_TRUE(waitFor(
      [&] {
        base.commandVelocity(0.3, 0.0);
        const auto now = base.latestOdometry();
        return robot.truePose().x_m - start.x_m > 0.15 && now && now->pose.x_m > 0.1 &&
               now->v_mps > 0.05;
      },
      30.0));
  base.commandVelocity(0.0, 0.0);
  EXPECT_NEAR(robot.truePose().y_m, start.y_m, 0.05);
  EXPECT_GT(robot.counts().velocity_commands, 0u);
  ASSERT_TRUE(waitFor([&] { return std::fabs(base.latestOdometry()->v_mps) < 1e-3; }, 30.0));
  std::printf("odometry %.1f Hz, scans %.1f Hz, frames %.1f Hz\n", base.odometryStats().rate_hz,
              lidar.stats().rate_hz, camera.stats().rate_hz);
}

TEST(Ros2SimRobot, JointsGoWhereTheyAreCommanded) {
  const Ros2Options o = options(7, "simjoints");
  Ros2SimRobot robot(robotOptions(o));
  Ros2Participant participant(o);
  Ros2Joints joints(participant, robot.jointOrder());
  ASSERT_EQ(robot.jointOrder(), (std::vector<std::string>{"pan", "tilt"}));
  ASSERT_TRUE(waitFor([&] { return joints.joints().size() == 2; }, 30.0));
  EXPECT_NEAR(joints.joints().at("tilt"), robot.robot().joints_deg.at("tilt"), 1e-6);
  ASSERT_TRUE(waitFor([&] { return joints.matchedCommandReaders() >= 1; }));
  ASSERT_TRUE(waitFor(
      [&] {
        joints.commandJoints({{"pan", 25.0}, {"tilt", 5.0}});
        const auto j = joints.joints();
        return std::fabs(j.at("pan") - 25.0) < 1e-6 && std::fabs(j.at("tilt") - 5.0) < 1e-6;
      },
      30.0));
}

TEST(Ros2SimRobot, RefusesABadFileWithAConfigError) {
  Ros2SimRobotOptions o = robotOptions(options(8, "simbad"));
  o.world_file = "/nonexistent/world.yaml";
  EXPECT_THROW(Ros2SimRobot robot(o), core::ConfigError);
}
