#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "clickgo/core/projection.hpp"
#include "nav_fixture.hpp"

namespace clickgo::nav {
namespace {

using test::SimRig;

core::Projector projectorFor(const SimRig& rig, const agent::CameraFrame& f) {
  const core::CameraRig cam = rig.robot.rig();
  return core::Projector(cam.camera(), cam.baseToOptical(f.joints_deg), rig.robot.max_range_m);
}

/// The first pixel down the centre column that the core projector refuses with `code`.
std::optional<core::Pixel> pixelWith(const core::Projector& p, core::Refusal code) {
  for (int v = 0; v < p.camera().height(); ++v) {
    const core::Pixel px{p.camera().width() / 2.0, static_cast<double>(v)};
    if (p.pixelToFloor(px).refusal == code)
      return px;
  }
  return std::nullopt;
}

void settle(SimRig& rig, double s = 0.5) {
  for (int i = 0; i < static_cast<int>(s / 0.05); ++i)
    rig.cycle();
}

ClickGoal clickOn(const agent::CameraFrame& f, core::Pixel px) {
  ClickGoal g;
  g.goal_id = 7;
  g.frame_id = f.frame_id;
  g.pixel = px;
  return g;
}

TEST(GoalPipeline, ImageRefusalsComeFromTheCoreProjection) {
  SimRig rig(test::world("open_space"));
  settle(rig);
  ASSERT_TRUE(rig.last_frame);
  const auto proj = projectorFor(rig, *rig.last_frame);
  EXPECT_EQ(rig.controller.submitClick(clickOn(*rig.last_frame, {-3.0, 200.0})).refusal,
            core::Refusal::outside_image);
  EXPECT_EQ(rig.controller.submitClick(clickOn(*rig.last_frame, {320.0, 480.5})).refusal,
            core::Refusal::outside_image);
  const auto above = pixelWith(proj, core::Refusal::above_horizon);
  ASSERT_TRUE(above) << "the preset camera should see the horizon";
  EXPECT_EQ(rig.controller.submitClick(clickOn(*rig.last_frame, *above)).refusal,
            core::Refusal::above_horizon);
  const auto far = pixelWith(proj, core::Refusal::beyond_range);
  ASSERT_TRUE(far);
  const GoalResult r = rig.controller.submitClick(clickOn(*rig.last_frame, *far));
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.refusal, core::Refusal::beyond_range);
  EXPECT_FALSE(r.message.empty());
  EXPECT_EQ(rig.controller.status().state, NavState::idle);
}

TEST(GoalPipeline, AClickOnAWallIsRefusedAndTheRobotDoesNotMove) {
  SimRig rig(test::world("wall_click"));
  settle(rig);
  const auto px = rig.simulator.truePixelOf({rig.world_def.goal.x_m, rig.world_def.goal.y_m});
  ASSERT_TRUE(px);
  const GoalResult r = rig.controller.submitClick(clickOn(*rig.last_frame, *px));
  EXPECT_EQ(r.refusal, core::Refusal::on_obstacle);
  const core::Pose2D before = rig.simulator.truePose();
  for (int i = 0; i < 40; ++i) {
    const VelocityCommand c = rig.cycle();
    EXPECT_EQ(c.v_mps, 0.0);
    EXPECT_EQ(c.w_radps, 0.0);
  }
  EXPECT_NEAR(rig.simulator.truePose().x_m, before.x_m, 1e-9);
  EXPECT_EQ(rig.controller.status().state, NavState::idle);
}

TEST(GoalPipeline, UnknownAndOldFramesAreStale) {
  SimRig rig(test::world("open_space"));
  settle(rig);
  const agent::CameraFrame old = *rig.last_frame;
  const auto px = rig.simulator.truePixelOf({2.0, 0.0});
  ASSERT_TRUE(px);
  ClickGoal unknown = clickOn(old, *px);
  unknown.frame_id = old.frame_id + 100000;
  EXPECT_EQ(rig.controller.submitClick(unknown).refusal, core::Refusal::stale_frame);
  settle(rig, 2.5);
  EXPECT_EQ(rig.controller.submitClick(clickOn(old, *px)).refusal, core::Refusal::stale_frame);
  // The same pixel on a fresh frame is fine.
  EXPECT_TRUE(rig.controller.submitClick(clickOn(*rig.last_frame, *px)).accepted);
}

TEST(GoalPipeline, AGoalTooTightAgainstAWallIsUnreachableAndOneInItOnObstacle) {
  SimRig rig(test::world("doorway"));  // wall face at x = 0.95 for |y| >= 0.4
  settle(rig);
  const double front = rig.robot.footprint_m.front().x();  // 0.22
  // 1.5 cm between the footprint and the wall: inside the clearance margin.
  GoalResult r = rig.controller.submitGoalOdom(1, {0.95 - front - 0.015, -1.0, 0.0}, false);
  EXPECT_EQ(r.refusal, core::Refusal::unreachable) << r.message;
  r = rig.controller.submitGoalOdom(2, {0.95, -1.0, 0.0}, false);
  EXPECT_EQ(r.refusal, core::Refusal::on_obstacle);
  r = rig.controller.submitGoalOdom(3, {0.95 - front - 0.10, -1.0, 0.0}, false);
  EXPECT_TRUE(r.accepted) << r.message;
}

TEST(GoalPipeline, NonFiniteInputIsRefusedWithoutCrashing) {
  SimRig rig(test::world("open_space"));
  settle(rig);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(rig.controller.submitClick(clickOn(*rig.last_frame, {nan, 100.0})).accepted);
  EXPECT_FALSE(rig.controller.submitClick(clickOn(*rig.last_frame, {100.0, inf})).accepted);
  ClickGoal g = clickOn(*rig.last_frame, {320.0, 400.0});
  g.heading_rad = nan;
  EXPECT_FALSE(rig.controller.submitClick(g).accepted);
  EXPECT_FALSE(rig.controller.submitGoalOdom(1, {nan, 0.0, 0.0}, false).accepted);
  EXPECT_FALSE(rig.controller.submitGoalOdom(1, {1.0, inf, 0.0}, false).accepted);
  EXPECT_EQ(rig.controller.status().state, NavState::idle);
  const VelocityCommand c = rig.cycle();
  EXPECT_EQ(c.v_mps, 0.0);
  // Broken sensor data is ignored; navigation still works afterwards.
  agent::LidarScan bad;
  bad.stamp_s = nan;
  rig.controller.onScan(bad);
  bad.stamp_s = rig.simulator.time_s();
  bad.angle_increment_rad = 0.01;
  bad.ranges_m.assign(360, std::numeric_limits<float>::quiet_NaN());
  rig.controller.onScan(bad);
  agent::OdometrySample o;
  o.stamp_s = rig.simulator.time_s();
  o.pose.x_m = inf;
  rig.controller.onOdometry(o);
  EXPECT_TRUE(std::isfinite(rig.controller.pose().x_m));
  ASSERT_TRUE(rig.controller.submitGoalOdom(2, {1.0, 0.0, 0.0}, true).accepted);
  EXPECT_EQ(rig.runUntilDone(30.0), NavState::arrived);
}

TEST(GoalPipeline, HeadingIsKeptUnlessGiven) {
  SimRig rig(test::world("open_space"));
  settle(rig);
  const auto px = rig.simulator.truePixelOf({2.0, 0.3});
  ASSERT_TRUE(px);
  GoalResult r = rig.controller.submitClick(clickOn(*rig.last_frame, *px));
  ASSERT_TRUE(r.accepted);
  EXPECT_NEAR(r.goal_odom.yaw_rad, rig.controller.pose().yaw_rad, 1e-6);
  EXPECT_NEAR(r.goal_odom.x_m, 2.0, 0.02);
  EXPECT_NEAR(r.goal_odom.y_m, 0.3, 0.02);
  ClickGoal g = clickOn(*rig.last_frame, *px);
  g.heading_rad = 1.0;
  r = rig.controller.submitClick(g);
  ASSERT_TRUE(r.accepted);
  EXPECT_NEAR(core::wrapAngle(r.goal_odom.yaw_rad - rig.controller.pose().yaw_rad), 1.0, 1e-6);
}

/// Steps the simulator in single physics sub-steps until a frame arrives; the robot pose
/// then is the pose at capture (to 5 ms of motion).
agent::CameraFrame nextFrame(SimRig& rig, const VelocityCommand& drive) {
  for (int i = 0; i < 100; ++i) {
    rig.simulator.step(0.005);
    if (auto o = rig.simulator.latestOdometry())
      rig.controller.onOdometry(*o);
    if (auto s = rig.simulator.takeScan())
      rig.controller.onScan(*s);
    rig.simulator.commandVelocity(drive.v_mps, drive.w_radps);
    if (auto f = rig.simulator.takeFrame()) {
      rig.controller.onFrame(*f);
      return *f;
    }
  }
  ADD_FAILURE() << "no frame";
  return {};
}

TEST(GoalPipeline, AClickOnAHalfSecondOldFrameWhileMovingLandsWhereTheFreshOneDoes) {
  SimRig rig(test::world("open_space"));
  settle(rig);
  const VelocityCommand drive{0.35, 0.25};
  for (int i = 0; i < 20; ++i)
    rig.cycle(0.05, drive);  // moving at speed
  const Eigen::Vector2d target{3.0, 0.8};
  const agent::CameraFrame old_frame = nextFrame(rig, drive);
  const auto old_px = rig.simulator.truePixelOf(target);
  ASSERT_TRUE(old_px);
  for (int i = 0; i < 10; ++i)
    rig.cycle(0.05, drive);  // 0.5 s later, still moving
  const agent::CameraFrame fresh = nextFrame(rig, drive);
  const auto fresh_px = rig.simulator.truePixelOf(target);
  ASSERT_TRUE(fresh_px);
  ASSERT_GT(rig.simulator.time_s() - old_frame.stamp_s, 0.45);
  ASSERT_GT(std::hypot(fresh_px->u - old_px->u, fresh_px->v - old_px->v), 10.0)
      << "the robot should have moved enough to change the pixel";
  const GoalResult a = rig.controller.submitClick(clickOn(old_frame, *old_px));
  ASSERT_TRUE(a.accepted) << a.message;
  rig.controller.cancel();
  const GoalResult b = rig.controller.submitClick(clickOn(fresh, *fresh_px));
  ASSERT_TRUE(b.accepted) << b.message;
  EXPECT_LT(std::hypot(a.goal_odom.x_m - b.goal_odom.x_m, a.goal_odom.y_m - b.goal_odom.y_m), 0.02);
  // Ideal odometry: the odometry frame is the world frame shifted to the start.
  EXPECT_NEAR(b.goal_odom.x_m, target.x(), 0.02);
  EXPECT_NEAR(b.goal_odom.y_m, target.y(), 0.02);
}

}  // namespace
}  // namespace clickgo::nav
