// on_obstacle: a beam toward the point returning before it, or a lidar point inside the
// footprint placed at the point.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "clickgo/core/goal_check.hpp"
#include "clickgo/core/robot_config.hpp"
#include "test_support.hpp"

namespace clickgo::test {
namespace {

using core::kPi;
using core::LidarView;
using core::Refusal;

TEST(PointInPolygon, ConcaveShapeEitherOrientation) {
  // An L: the notch (0.5..1, 0.5..1) is outside.
  core::Polygon2D l{{0.0, 0.0}, {1.0, 0.0}, {1.0, 0.5}, {0.5, 0.5}, {0.5, 1.0}, {0.0, 1.0}};
  for (int pass = 0; pass < 2; ++pass) {
    EXPECT_TRUE(core::pointInPolygon(l, {0.25, 0.25}));
    EXPECT_TRUE(core::pointInPolygon(l, {0.75, 0.25}));
    EXPECT_TRUE(core::pointInPolygon(l, {0.25, 0.75}));
    EXPECT_FALSE(core::pointInPolygon(l, {0.75, 0.75}));
    EXPECT_FALSE(core::pointInPolygon(l, {1.5, 0.25}));
    EXPECT_FALSE(core::pointInPolygon(l, {-0.1, 0.5}));
    std::reverse(l.begin(), l.end());  // clockwise: same answers
  }
  EXPECT_FALSE(core::pointInPolygon({}, {0.0, 0.0}));
}

/// 360 beams from `origin`, ranges from a function of the angle.
template <typename F>
LidarView scanOf(Eigen::Vector2d origin, F range_of) {
  LidarView v;
  v.origin_m = origin;
  v.range_max_m = 6.0;
  for (int i = 0; i < 360; ++i) {
    const double a = core::wrapAngle(core::degToRad(i));
    v.angles_rad.push_back(a);
    v.ranges_m.push_back(range_of(a));
  }
  return v;
}

const core::Polygon2D kFootprint{{0.25, 0.2}, {-0.25, 0.2}, {-0.25, -0.2}, {0.25, -0.2}};

TEST(GoalCheck, BeamReturningBeforeThePointBlocks) {
  // An obstacle 1.5 m straight ahead; the rest is far.
  const LidarView scan =
      scanOf({0.0, 0.0}, [](double a) { return std::abs(a) < 0.05 ? 1.5 : 5.5; });
  EXPECT_EQ(core::checkFloorPoint({3.0, 0.0}, scan, {}, 0.0), Refusal::on_obstacle);
  EXPECT_EQ(core::checkFloorPoint({1.0, 0.0}, scan, {}, 0.0), Refusal::none);
  // Within the margin (a return just before the point) does not block by the beam test.
  EXPECT_EQ(core::checkFloorPoint({1.53, 0.0}, scan, {}, 0.0), Refusal::none);
  EXPECT_EQ(core::checkFloorPoint({1.60, 0.0}, scan, {}, 0.0), Refusal::on_obstacle);
  // A point off to the side is not blocked by that obstacle.
  EXPECT_EQ(core::checkFloorPoint({3.0, 1.5}, scan, {}, 0.0), Refusal::none);
}

TEST(GoalCheck, NoReturnAndReturnsBeyondThePointDoNotBlock) {
  for (double r : {std::nan(""), 0.0, -1.0, 7.0, HUGE_VAL}) {
    const LidarView scan = scanOf({0.0, 0.0}, [r](double) { return r; });
    EXPECT_EQ(core::checkFloorPoint({3.0, 0.5}, scan, kFootprint, 0.3), Refusal::none) << r;
  }
  const LidarView wall = scanOf({0.0, 0.0}, [](double) { return 5.0; });
  EXPECT_EQ(core::checkFloorPoint({2.0, 0.0}, wall, kFootprint, 0.0), Refusal::none);
  // Beyond the wall: blocked.
  EXPECT_EQ(core::checkFloorPoint({5.5, 0.0}, wall, {}, 0.0), Refusal::on_obstacle);
}

TEST(GoalCheck, LidarPointInsideTheFootprintAtTheGoalBlocks) {
  // A thin post at (2.0, 0.15): the beam toward (2.0, -0.05) misses it, but the robot standing
  // there would overlap it.
  const Eigen::Vector2d post(2.0, 0.15);
  const double post_angle = std::atan2(post.y(), post.x());
  const LidarView scan = scanOf({0.0, 0.0}, [&](double a) {
    return std::abs(core::wrapAngle(a - post_angle)) < 0.009 ? post.norm() : 5.9;
  });
  EXPECT_EQ(core::checkFloorPoint({2.0, -0.05}, scan, {}, 0.0), Refusal::none);
  EXPECT_EQ(core::checkFloorPoint({2.0, -0.05}, scan, kFootprint, 0.0), Refusal::on_obstacle);
  // Turned by 90 deg the footprint is 0.5 m along y and still covers it; moved away it does not.
  EXPECT_EQ(core::checkFloorPoint({2.0, -0.05}, scan, kFootprint, kPi / 2), Refusal::on_obstacle);
  EXPECT_EQ(core::checkFloorPoint({2.0, -0.30}, scan, kFootprint, 0.0), Refusal::none);
}

TEST(GoalCheck, MakeLidarViewReexpressesTheScan) {
  // Sensor 0.2 m ahead of the base, turned 90 deg left; one beam straight ahead of the sensor
  // returns at 1 m: the point is at (0.2, 1.0) in the scan's base frame.
  const std::vector<double> angles{0.0, kPi / 2};
  const std::vector<double> ranges{1.0, std::nan("")};
  const LidarView v = core::makeLidarView(angles, ranges, 6.0, {0.2, 0.0, kPi / 2});
  EXPECT_NEAR(v.origin_m.x(), 0.2, 1e-12);
  EXPECT_NEAR(v.angles_rad[0], kPi / 2, 1e-12);
  // The base moved 1 m forward since the scan: target_T_scanbase = (-1, 0, 0).
  const LidarView moved =
      core::makeLidarView(angles, ranges, 6.0, {0.2, 0.0, kPi / 2}, {-1.0, 0.0, 0.0});
  const Eigen::Vector2d hit =
      moved.origin_m + moved.ranges_m[0] * Eigen::Vector2d(std::cos(moved.angles_rad[0]),
                                                           std::sin(moved.angles_rad[0]));
  EXPECT_NEAR(hit.x(), -0.8, 1e-12);
  EXPECT_NEAR(hit.y(), 1.0, 1e-12);
  EXPECT_EQ(moved.range_max_m, 6.0);
}

TEST(GoalCheck, CheckClickCombinesImageAndScan) {
  const core::RobotConfig cfg = core::loadRobotConfig(robotFile("webot.yaml"));
  const core::Projector pr(core::CameraModel(cfg.camera), cfg.rig().baseToOptical(cfg.joints_deg),
                           cfg.max_range_m);
  const core::Pixel px{320, 350};
  const core::FloorHit free_hit = pr.pixelToFloor(px);
  ASSERT_TRUE(free_hit.ok());
  const double d = free_hit.point_m.norm();
  const LidarView blocked =
      scanOf({0.0, 0.0}, [d](double a) { return std::abs(a) < 0.1 ? d / 2 : 5.9; });
  const LidarView clear = scanOf({0.0, 0.0}, [](double) { return 5.9; });
  EXPECT_EQ(core::checkClick(pr, px, &blocked, cfg.footprint_m).refusal, Refusal::on_obstacle);
  EXPECT_TRUE(core::checkClick(pr, px, &clear, cfg.footprint_m).ok());
  EXPECT_TRUE(core::checkClick(pr, px, nullptr, cfg.footprint_m).ok());
  // Image refusals come first.
  EXPECT_EQ(core::checkClick(pr, {320, 0}, &blocked, cfg.footprint_m).refusal,
            Refusal::above_horizon);
  EXPECT_EQ(core::checkClick(pr, {-3, 0}, &clear, cfg.footprint_m).refusal, Refusal::outside_image);
}

}  // namespace
}  // namespace clickgo::test
