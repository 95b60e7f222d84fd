#include <gtest/gtest.h>

#include <cmath>

#include "clickgo/bench/runner.hpp"
#include "nav_fixture.hpp"

namespace clickgo::nav {
namespace {

bench::TrialResult trial(const std::string& world, bool click = true) {
  bench::RunOptions o;
  o.noise = sim::NoiseKind::ideal;
  o.operator_click = click;
  return bench::runTrial(test::world(world), test::webot(), o, 0);
}

void expectArrived(const bench::TrialResult& r, double tol_m) {
  EXPECT_EQ(r.final_state, "arrived") << r.reason;
  EXPECT_TRUE(r.success) << r.reason;
  EXPECT_FALSE(r.collided);
  EXPECT_LT(r.posError(), tol_m);
  EXPECT_LT(std::abs(r.dyaw_rad), 0.05);
}

TEST(Navigation, OpenSpaceArrivesWithIdealNoise) {
  expectArrived(trial("open_space"), 0.03);
}

TEST(Navigation, DoorwayArrivesWithIdealNoise) {
  expectArrived(trial("doorway"), 0.03);
}

TEST(Navigation, BlockArrivesWithIdealNoise) {
  expectArrived(trial("block"), 0.03);
}

TEST(Navigation, BlockArrivesGivenTheFloorGoalDirectly) {
  expectArrived(trial("block", false), 0.03);
}

TEST(Navigation, FarGoalBeyondThePtgReachArrives) {
  expectArrived(trial("far_goal"), 0.05);
}

TEST(Navigation, AGoalBehindAWallFailsWithAReasonInsteadOfCircling) {
  test::SimRig rig(test::world("wall_click"));  // wall across the whole room at x = 1.6
  for (int i = 0; i < 10; ++i)
    rig.cycle();
  const GoalResult g = rig.controller.submitGoalOdom(1, {2.6, 0.0, 0.0}, true);
  ASSERT_TRUE(g.accepted) << "the lidar cannot see behind the wall: " << g.message;
  const NavState s = rig.runUntilDone(60.0);
  EXPECT_EQ(s, NavState::failed);
  EXPECT_FALSE(rig.controller.status().reason.empty());
  EXPECT_FALSE(rig.simulator.collided());
  EXPECT_LT(rig.simulator.pathLength_m(), 9.0) << "it should give up, not wander";
  // Stopped once failed.
  const VelocityCommand c = rig.cycle();
  EXPECT_EQ(c.v_mps, 0.0);
  EXPECT_EQ(c.w_radps, 0.0);
}

TEST(Navigation, CancelStopsAndPlannedPathIsInTheOdometryFrame) {
  test::SimRig rig(test::world("open_space"));
  for (int i = 0; i < 10; ++i)
    rig.cycle();
  ASSERT_TRUE(rig.controller.submitGoalOdom(1, {2.0, 0.5, 0.0}, true).accepted);
  for (int i = 0; i < 10; ++i)
    rig.cycle();
  EXPECT_EQ(rig.controller.status().state, NavState::navigating);
  const auto path = rig.controller.plannedPath();
  ASSERT_GE(path.size(), 2u);
  EXPECT_NEAR(path.back().x_m, 2.0, 1e-9);
  EXPECT_NEAR(path.back().y_m, 0.5, 1e-9);
  EXPECT_LT(std::hypot(path.front().x_m - rig.controller.pose().x_m,
                       path.front().y_m - rig.controller.pose().y_m),
            0.5);
  rig.controller.cancel();
  EXPECT_EQ(rig.controller.status().state, NavState::cancelled);
  const VelocityCommand c = rig.cycle();
  EXPECT_EQ(c.v_mps, 0.0);
  EXPECT_TRUE(rig.controller.plannedPath().empty());
}

TEST(Navigation, LidarStaleStopsTheRobot) {
  test::SimRig rig(test::world("open_space"));
  for (int i = 0; i < 10; ++i)
    rig.cycle();
  ASSERT_TRUE(rig.controller.submitGoalOdom(1, {2.0, 0.0, 0.0}, true).accepted);
  for (int i = 0; i < 10; ++i)
    rig.cycle();
  // Keep odometry flowing but drop every scan for 1 s.
  VelocityCommand c;
  for (int i = 0; i < 20; ++i) {
    rig.simulator.step(0.05);
    if (auto o = rig.simulator.latestOdometry())
      rig.controller.onOdometry(*o);
    (void)rig.simulator.takeScan();
    c = rig.controller.tick();
    rig.simulator.commandVelocity(c.v_mps, c.w_radps);
  }
  EXPECT_EQ(c.v_mps, 0.0);
  EXPECT_EQ(rig.controller.status().reason, "lidar stale");
}

}  // namespace
}  // namespace clickgo::nav
