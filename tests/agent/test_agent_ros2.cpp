// The whole chain on the ROS 2 wire: console -> agent (hardware file: every stream over
// ROS 2) -> the simulator served as a ROS 2 robot. No ROS installation: both ends speak the
// ROS 2 conventions over Fast DDS.
#include <gtest/gtest.h>
#include <unistd.h>

#include <sstream>

#include "agent_test_util.hpp"
#include "clickgo/core/hardware_config.hpp"
#include "clickgo/core/robot_config.hpp"
#include "clickgo/ros2/sim_robot.hpp"
#include "clickgo/service/agent_service.hpp"
#include "clickgo/service/console_client.hpp"
#include "hardware_parts.hpp"

namespace clickgo::service {
namespace {

TEST(AgentRos2, AConsoleDrivesASimulatedRos2RobotThroughTheAgent) {
  const std::string ns = "clickgo_agent_test_" + std::to_string(::getpid());
  const int ros2_domain = 20 + static_cast<int>(::getpid() % 10);
  ros2::Ros2SimRobotOptions r;
  r.robot_file = std::string(CLICKGO_TEST_RESOURCES) + "/robots/webot.yaml";
  r.world_file = std::string(CLICKGO_TEST_RESOURCES) + "/worlds/open_space.yaml";
  r.ros2.domain_id = ros2_domain;
  r.ros2.namespace_ = ns;
  r.ros2.loopback_only = true;
  ros2::Ros2SimRobot robot(r);

  AgentOptions o = test::agentOptions();
  o.log_json = true;
  o.hardware_file = std::string(CLICKGO_TEST_RESOURCES) + "/hardware/sim_ros2.yaml";
  core::HardwareConfig hw = core::loadHardwareConfig(o.hardware_file);
  hw.ros2.domain = ros2_domain;
  hw.ros2.namespace_ = ns;
  std::stringstream log;
  AgentService agent(o, log,
                     detail::makeHardwareParts(hw, core::loadRobotConfig(o.robot_file), o));
  agent.start();
  const hardware::StreamReport report = agent.waitForHardware(10.0);
  ASSERT_TRUE(report.ok) << report.missing << ": " << report.line;
  EXPECT_GT(report.odom_hz, 20.0) << report.line;
  EXPECT_GT(report.scan_hz, 5.0) << report.line;
  EXPECT_EQ(report.camera_width_px, 640) << report.line;
  EXPECT_NE(log.str().find("\"hardware_ready\""), std::string::npos);

  ConsoleClientOptions c;
  c.domain_id = o.domain_id;
  c.robot_id = o.robot_id;
  c.loopback_only = true;
  c.lease_duration_s = 1.0;
  ConsoleClient console(c);
  transport::VideoFrame frame;
  ASSERT_TRUE(console.waitForFrame(10.0, &frame)) << "the robot's camera reaches the console";
  EXPECT_EQ(frame.width_px, 640);
  ASSERT_GE(test::waitUntil([&] { return agent.snapshot().link == "up"; }, 10.0), 0.0);
  const double x0 = robot.truePose().x_m;
  console.startJoystick(0.3, 0.0);
  EXPECT_GE(test::waitUntil([&] { return robot.truePose().x_m > x0 + 0.1; }, 10.0), 0.0)
      << "the ROS 2 robot moved forward";
  console.stopJoystick();
  EXPECT_GE(robot.counts().velocity_commands, 10u);
  agent.stop();
}

}  // namespace
}  // namespace clickgo::service
