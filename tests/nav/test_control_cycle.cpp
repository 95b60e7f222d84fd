/// The one control cycle (agent, bench and these tests): navigation goes through safety, the
/// navigator ticks on the sensor clock, timings leave the simulator's work out.

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "clickgo/cycle/control_cycle.hpp"
#include "nav_fixture.hpp"

namespace clickgo::nav {
namespace {

/// The simulator with its lidar unplugged after a time (scans dropped).
class LidarCut final : public agent::RobotDriver {
 public:
  explicit LidarCut(sim::Simulator& s) : sim_(s) {}
  void commandVelocity(double v_mps, double w_radps) override {
    sim_.commandVelocity(v_mps, w_radps);
  }
  void commandJoints(const core::JointValues& j) override { sim_.commandJoints(j); }
  std::optional<agent::OdometrySample> latestOdometry() override { return sim_.latestOdometry(); }
  std::optional<agent::LidarScan> takeScan() override {
    auto s = sim_.takeScan();
    return cut ? std::nullopt : s;
  }
  std::optional<agent::CameraFrame> takeFrame() override { return sim_.takeFrame(); }
  core::JointValues joints() const override { return sim_.joints(); }
  bool cut = false;

 private:
  sim::Simulator& sim_;
};

/// A goal 2 m ahead, accepted after the robot has settled.
void startGoal(test::SimRig& rig) {
  for (int i = 0; i < 10; ++i)
    rig.cycle();
  const GoalResult g = rig.controller.submitGoalOdom(1, {2.0, 0.0, 0.0}, true);
  ASSERT_TRUE(g.accepted) << g.message;
}

TEST(ControlCycle, WithoutTheLinkOfAConsoleInControlTheBaseGetsZero) {
  test::SimRig rig(test::world("open_space"));
  startGoal(rig);
  rig.loop.supervisor().setLink(core::LinkState::lost);
  bool navigator_drove = false;
  for (int i = 0; i < 20; ++i) {
    const VelocityCommand nav = rig.cycle();
    navigator_drove = navigator_drove || nav.v_mps > 0.0;
    EXPECT_EQ(rig.loop.commandedV_mps(), 0.0);
    EXPECT_EQ(rig.loop.commandedW_radps(), 0.0);
  }
  EXPECT_EQ(rig.loop.output().safety.stop_cause, "link_lost");
  EXPECT_EQ(rig.controller.status().state, NavState::suspended) << "link loss suspends the goal";
  EXPECT_LT(rig.simulator.pathLength_m(), 0.05);
  EXPECT_FALSE(navigator_drove) << "a suspended goal drives nothing either";
}

TEST(ControlCycle, TheNavigatorsCommandDrivesTheBaseThroughTheGovernor) {
  test::SimRig rig(test::world("open_space"));
  startGoal(rig);
  double max_v = 0.0;
  for (int i = 0; i < 60; ++i) {
    rig.cycle();
    max_v = std::max(max_v, rig.loop.commandedV_mps());
  }
  EXPECT_GT(max_v, 0.1);
  EXPECT_LE(max_v, rig.robot.max_speed_mps + 1e-9) << "the robot file's limit";
  EXPECT_GT(rig.simulator.pathLength_m(), 0.3);
}

TEST(ControlCycle, ASilentLidarStopsTheRobotWithItsCause) {
  const sim::World w = test::world("open_space");
  const core::RobotConfig robot = test::webot();
  sim::SimOptions so;
  so.render_camera = false;
  sim::Simulator simulator(w, robot, so);
  LidarCut driver(simulator);
  cycle::CycleConfig cc;
  cc.safety = cycle::safetyConfigFor(robot);
  cycle::ControlCycle loop(driver, robot, simulator.clock(), simulator.clock(), cc);
  loop.supervisor().setLink(core::LinkState::up);
  for (int i = 0; i < 20; ++i) {
    simulator.step(0.05);
    loop.run();
  }
  ASSERT_TRUE(loop.controller().submitGoalOdom(1, {2.0, 0.0, 0.0}, true).accepted);
  for (int i = 0; i < 20; ++i) {
    simulator.step(0.05);
    loop.run();
  }
  EXPECT_GT(loop.commandedV_mps(), 0.0);
  driver.cut = true;
  double stopped_after_s = -1.0;
  for (int i = 0; i < 40 && stopped_after_s < 0.0; ++i) {
    simulator.step(0.05);
    loop.run();
    if (loop.output().safety.stop_cause == "lidar_stale")
      stopped_after_s = 0.05 * (i + 1);
  }
  ASSERT_GT(stopped_after_s, 0.0) << "no lidar_stale stop";
  EXPECT_LE(stopped_after_s, 0.5 + 0.05 + 0.1) << "the lidar limit plus one scan period";
  EXPECT_EQ(loop.commandedV_mps(), 0.0);
  EXPECT_EQ(loop.commandedW_radps(), 0.0);
}

TEST(ControlCycle, TheNavigatorTicksOnTheSensorClockNotEveryCycle) {
  test::SimRig rig(test::world("open_space"));
  int ticks = 0;
  for (int i = 0; i < 100; ++i) {  // 1 s of 10 ms cycles, as the agent runs them
    rig.simulator.step(0.01);
    ticks += rig.loop.run().ticked ? 1 : 0;
  }
  EXPECT_GE(ticks, 19);  // 20 Hz, not 100 Hz and not one tick in two
  EXPECT_LE(ticks, 21);
  EXPECT_TRUE(rig.loop.run(true).ticked) << "tick_now ticks at once";
}

TEST(ControlCycle, TimingsCountEveryCycleAndLeaveTheFrameHookOut) {
  const core::RobotConfig robot = test::webot();
  sim::SimOptions so;
  so.render_camera = false;
  sim::Simulator simulator(test::world("open_space"), robot, so);
  agent::SteadyClock steady;  // computation in real seconds, as the agent measures it
  cycle::CycleConfig cc;
  cc.safety = cycle::safetyConfigFor(robot);
  cycle::ControlCycle loop(simulator, robot, steady, simulator.clock(), cc);
  int hooked = 0;
  loop.setFrameHook([&](agent::CameraFrame&) {
    ++hooked;
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
  });
  for (int i = 0; i < 20; ++i) {
    simulator.step(0.05);
    loop.run();
  }
  const cycle::CycleTimings t = loop.takeTimings();
  ASSERT_GT(hooked, 5) << "the simulator makes frames at 30 fps";
  ASSERT_EQ(t.compute_s.size(), 20u);
  ASSERT_EQ(t.command_steady_s.size(), 20u);
  for (double c : t.compute_s)
    EXPECT_LT(c, 0.03) << "the hook's 30 ms are not the cycle's";
  ASSERT_EQ(t.odometry_age_s.size(), 20u) << "a new odometry sample every 50 ms step";
  for (double age : t.odometry_age_s) {
    EXPECT_GE(age, 0.0);
    EXPECT_LT(age, 0.06);
  }
  EXPECT_TRUE(loop.takeTimings().compute_s.empty()) << "taken";
}

TEST(ControlCycle, TheJoystickTakesOverAndTheGoalIsCancelled) {
  test::SimRig rig(test::world("open_space"));
  startGoal(rig);
  rig.cycle();
  const double now = rig.simulator.time_s();
  rig.loop.supervisor().onJoystick({now, 1, 0.1, 0.0, true});
  rig.cycle();
  EXPECT_EQ(rig.controller.status().state, NavState::cancelled);
  EXPECT_NEAR(rig.loop.commandedV_mps(), 0.1, 0.1);
  EXPECT_TRUE(rig.loop.output().safety.from_joystick);
}

}  // namespace
}  // namespace clickgo::nav
