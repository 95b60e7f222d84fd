// Goal refiner on frames rendered by the simulator: the agent's camera model is off by a
// known tilt bias, so a far click lands off the true goal; matching the floor around the
// goal in a closer frame brings it back.

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "clickgo/core/projection.hpp"
#include "clickgo/nav/goal_refiner.hpp"
#include "clickgo/sim/simulator.hpp"
#include "nav_fixture.hpp"

namespace clickgo::nav::test {
namespace {

struct RefinerScene {
  explicit RefinerScene(const std::string& world_name)
      : robot(webot()), world_def(world(world_name)), simulator(world_def, robot, {}) {
    // The agent believes the tilt is 0.4 deg more than it is: its projection is biased.
    biased_joints = simulator.joints();
    biased_joints["tilt"] += 0.4;
  }

  /// The view now, as the agent would have it (grey image, true pose: ideal odometry).
  RefinerView view() const {
    RefinerView v;
    cv::cvtColor(simulator.renderNow(), v.grey, cv::COLOR_BGR2GRAY);
    v.pose_odom = simulator.truePose();  // the world start is the odometry origin
    v.joints_deg = biased_joints;
    return v;
  }

  /// Where the agent projects the pixel of the true goal (no click noise).
  Eigen::Vector2d rawClick() const {
    const Eigen::Vector2d goal{world_def.goal.x_m, world_def.goal.y_m};
    const auto px = simulator.truePixelOf(goal);
    EXPECT_TRUE(px.has_value());
    const core::CameraRig rig = robot.rig();
    const core::Projector projector(rig.camera(), rig.baseToOptical(biased_joints), 10.0);
    const core::FloorHit hit = projector.pixelToFloor(*px);
    EXPECT_TRUE(hit.ok() || hit.refusal == core::Refusal::beyond_range);
    return core::transformPoint(simulator.truePose(), hit.point_m);
  }

  /// Drives straight on until the true x passes `x_m`, then stops.
  void driveTo(double x_m) {
    for (int i = 0; i < 2000 && simulator.truePose().x_m < x_m; ++i) {
      simulator.commandVelocity(0.4, 0.0);
      simulator.step(0.05);
    }
    simulator.commandVelocity(0.0, 0.0);
    for (int i = 0; i < 20; ++i)
      simulator.step(0.05);
  }

  double errorOf(const Eigen::Vector2d& p) const {
    return (p - Eigen::Vector2d(world_def.goal.x_m, world_def.goal.y_m)).norm();
  }

  core::RobotConfig robot;
  sim::World world_def;
  sim::Simulator simulator;
  core::JointValues biased_joints;
};

TEST(GoalRefiner, CloserFrameCorrectsABiasedFarClick) {
  RefinerScene s("far_goal");  // goal 5 m ahead on a floor mark
  const Eigen::Vector2d raw = s.rawClick();
  const double raw_err = s.errorOf(raw);
  ASSERT_GT(raw_err, 0.08) << "the bias should matter at 5 m";

  GoalRefiner refiner(s.robot.rig());
  ASSERT_TRUE(refiner.start(s.view(), raw));
  EXPECT_FALSE(refiner.due(4.0));

  Eigen::Vector2d goal = raw;
  for (const double x : {1.6, 2.5, 3.1}) {
    s.driveTo(x);
    const double dist = (goal - Eigen::Vector2d(s.simulator.truePose().x_m, 0.0)).norm();
    ASSERT_TRUE(refiner.due(dist)) << "at " << dist << " m";
    const auto r = refiner.refine(s.view(), goal, dist);
    ASSERT_TRUE(r.has_value()) << "no match at " << dist << " m";
    EXPECT_GT(r->score, 0.6);
    goal = r->goal_odom;
    EXPECT_FALSE(refiner.due(dist)) << "one refinement per distance step";
  }
  EXPECT_EQ(refiner.refinements(), 3);
  const double refined_err = s.errorOf(goal);
  // The bias at ~2 m is about a quarter of that at 5 m.
  EXPECT_LT(refined_err, 0.5 * raw_err) << "raw " << raw_err << " m, refined " << refined_err;
  EXPECT_LT(refined_err, 0.04);
}

TEST(GoalRefiner, NearClickDoesNotEngage) {
  RefinerScene s("open_space");  // goal 2 m ahead
  GoalRefiner refiner(s.robot.rig());
  EXPECT_FALSE(refiner.start(s.view(), s.rawClick()));
  EXPECT_FALSE(refiner.engaged());
  EXPECT_FALSE(refiner.due(1.5));
}

TEST(GoalRefiner, MatchShiftIsFoundInSyntheticOrthophotos) {
  // A textured square and the same texture moved by (3, -2) cells: the NCC peak is there.
  cv::Mat big(80, 80, CV_32FC1);
  cv::randu(big, 0.f, 255.f);
  cv::GaussianBlur(big, big, cv::Size(5, 5), 1.5);
  Orthophoto search{big, cv::Mat(80, 80, CV_8UC1, cv::Scalar(255))};
  Orthophoto templ{big(cv::Rect(10 + 3, 10 - 2, 60, 60)).clone(),
                   cv::Mat(60, 60, CV_8UC1, cv::Scalar(255))};
  // Invalid cells in the template (e.g. under an obstacle) are ignored.
  templ.mask(cv::Rect(0, 0, 20, 60)).setTo(0);
  templ.image(cv::Rect(0, 0, 20, 60)).setTo(0.f);
  const cv::Mat score = maskedNcc(search, templ, 0.4);
  ASSERT_EQ(score.rows, 21);
  ASSERT_EQ(score.cols, 21);
  double best = 0.0;
  cv::Point at;
  cv::minMaxLoc(score, nullptr, &best, nullptr, &at);
  EXPECT_EQ(at, cv::Point(13, 8));
  EXPECT_GT(best, 0.99);
}

}  // namespace
}  // namespace clickgo::nav::test

namespace clickgo::nav::test {
namespace {

TEST(GoalRefiner, ControllerRefinesAFarClickWhileDriving) {
  // Realistic noise (this seed's camera is off by about 20 cm at 5 m), every frame rendered.
  SimRig rig(world("far_goal"), sim::NoiseKind::realistic, 1000004, true);
  for (int i = 0; i < 10; ++i)
    rig.cycle();
  ASSERT_TRUE(rig.last_frame.has_value());
  const Eigen::Vector2d truth{rig.world_def.goal.x_m, rig.world_def.goal.y_m};
  const auto px = rig.simulator.truePixelOf(truth);
  ASSERT_TRUE(px.has_value());
  ClickGoal click;
  click.goal_id = 1;
  click.frame_id = rig.last_frame->frame_id;
  click.pixel = *px;
  const GoalResult g = rig.controller.submitClick(click);
  ASSERT_TRUE(g.accepted) << g.message;
  const core::Pose2D raw_world = core::compose(rig.world_def.start, g.goal_odom);
  const double raw_err = std::hypot(raw_world.x_m - truth.x(), raw_world.y_m - truth.y());
  ASSERT_GT(raw_err, 0.08) << "this seed's camera bias should matter at 5 m";
  EXPECT_FALSE(rig.controller.wantsFrameImage()) << "nothing due at 5 m";

  EXPECT_EQ(rig.runUntilDone(60.0), NavState::arrived) << rig.controller.status().reason;
  EXPECT_GE(rig.controller.status().goal_refinements, 2);
  const core::Pose2D end = rig.simulator.truePose();
  const double end_err = std::hypot(end.x_m - truth.x(), end.y_m - truth.y());
  EXPECT_LT(end_err, 0.5 * raw_err) << "raw " << raw_err << " m, at the end " << end_err << " m";
  EXPECT_FALSE(rig.simulator.collided());
}

}  // namespace
}  // namespace clickgo::nav::test
