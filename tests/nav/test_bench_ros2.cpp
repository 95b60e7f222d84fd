/// clickgo-bench --via ros2: the same trial through the ROS 2 wire (the simulator served as a
/// stepped ROS 2 robot, the agent's ROS 2 drivers) lands where the direct trial lands.

#include <gtest/gtest.h>
#include <unistd.h>

#include "clickgo/bench/ros2_rig.hpp"
#include "clickgo/bench/runner.hpp"
#include "nav_fixture.hpp"

namespace clickgo::bench {
namespace {

Ros2RigOptions rigOptions() {
  Ros2RigOptions o;
  o.domain_id = 100 + static_cast<int>(getpid() % 50);  // private to this test process
  o.namespace_ = "benchtest" + std::to_string(getpid());
  return o;
}

TEST(BenchViaRos2, ATrialThroughTheRos2WireLandsWhereTheDirectOneDoes) {
  const sim::World w = nav::test::world("doorway");
  const core::RobotConfig robot = nav::test::webot();
  RunOptions o;
  o.noise = sim::NoiseKind::realistic;
  o.seed = 3;
  const TrialResult direct = runTrial(w, robot, o, 0);
  const TrialResult ros2 = runTrial(w, robot, o, 0, ros2Rig(rigOptions()));
  ASSERT_TRUE(direct.success) << direct.reason;
  EXPECT_TRUE(ros2.success) << ros2.reason;
  EXPECT_FALSE(ros2.collided);
  EXPECT_EQ(ros2.samples_lost, 0u) << "loopback, lockstep: nothing lost";
  EXPECT_NEAR(ros2.dx_m, direct.dx_m, 0.01);
  EXPECT_NEAR(ros2.dy_m, direct.dy_m, 0.01);
  EXPECT_NEAR(ros2.time_s, direct.time_s, 0.5);
}

}  // namespace
}  // namespace clickgo::bench
