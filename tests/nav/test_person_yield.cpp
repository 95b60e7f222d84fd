/// @file test_person_yield.cpp
/// @brief PersonYield (getting out of a walking person's way), closed loop with a kinematic
/// robot: people who keep walking (head-on, from behind, crossing over the robot, a pair, at
/// 0.4-1.2 m/s, either side) never reach the robot; in a corridor it backs away along it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "clickgo/nav/person_yield.hpp"

namespace clickgo::nav {
namespace {

core::Polygon2D webotFootprint() {
  return {{0.22, 0.20}, {-0.22, 0.20}, {-0.22, -0.20}, {0.22, -0.20}};
}

/// Gap between a disc and the robot's footprint at `pose` (negative: overlap).
double gap(const core::Pose2D& pose, const Eigen::Vector2d& centre, double radius) {
  const Eigen::Vector2d c = core::transformPoint(core::inverse(pose), centre);
  const double dx = std::max({-0.22 - c.x(), c.x() - 0.22, 0.0});
  const double dy = std::max({-0.20 - c.y(), c.y() - 0.20, 0.0});
  return std::hypot(dx, dy) - radius;
}

struct Walker {
  Eigen::Vector2d from;
  Eigen::Vector2d velocity;
};

struct Result {
  double min_gap_m = 1e9;
  bool yielded = false;
  core::Pose2D final_pose;
};

/// The robot stands at the origin facing +x (its goal 3 m ahead); people walk in straight
/// lines at constant velocity whatever happens. Every 0.05 s the yield decides; the robot
/// follows its command with the webot's limits (0.4 m/s, 90 deg/s, 0.5 m/s^2). Walls: lidar
/// points along y = +-wall_y_m when wall_y_m > 0.
Result run(const std::vector<Walker>& walkers, double wall_y_m = 0.0, double duration_s = 8.0) {
  PersonYield yield(webotFootprint(), YieldLimits{});
  core::Pose2D pose;
  double v = 0.0, w = 0.0;
  Result out;
  const double dt = 0.05;
  std::vector<Eigen::Vector2d> walls;
  if (wall_y_m > 0.0) {
    for (double x = -3.0; x <= 6.0; x += 0.05) {
      walls.emplace_back(x, wall_y_m);
      walls.emplace_back(x, -wall_y_m);
    }
  }
  for (double t = 0.0; t < duration_s; t += dt) {
    std::vector<YieldPerson> people;
    for (const Walker& k : walkers) {
      const Eigen::Vector2d p = k.from + k.velocity * t;
      out.min_gap_m = std::min(out.min_gap_m, gap(pose, p, 0.25));
      const core::Pose2D inv = core::inverse(pose);
      YieldPerson yp;
      yp.position_m = core::transformPoint(inv, p);
      const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
      yp.velocity_mps = {c * k.velocity.x() + s * k.velocity.y(),
                         -s * k.velocity.x() + c * k.velocity.y()};
      people.push_back(yp);
    }
    std::vector<Eigen::Vector2d> obstacles;
    const core::Pose2D inv = core::inverse(pose);
    for (const auto& q : walls)
      obstacles.push_back(core::transformPoint(inv, q));
    const core::Pose2D goal_rel = core::compose(inv, core::Pose2D{3.0, 0.0, 0.0});
    const YieldCommand c =
        yield.update(pose, people, obstacles, v, w, {goal_rel.x_m, goal_rel.y_m});
    double vc = 0.0, wc = 0.0;
    if (c.active) {
      out.yielded = true;
      vc = c.v_mps;
      wc = c.w_radps;
    }
    vc = std::clamp(vc, -0.4, 0.4);
    wc = std::clamp(wc, -core::degToRad(90.0), core::degToRad(90.0));
    v += std::clamp(vc - v, -0.5 * dt, 0.5 * dt);
    w += std::clamp(wc - w, -core::kPi * dt, core::kPi * dt);
    const double mid = pose.yaw_rad + 0.5 * w * dt;
    pose.x_m += v * dt * std::cos(mid);
    pose.y_m += v * dt * std::sin(mid);
    pose.yaw_rad += w * dt;
    if (wall_y_m > 0.0) {
      for (const auto& q : walls)
        EXPECT_GT(gap(pose, q, 0.0), 0.0) << "the robot drove into the wall at t " << t;
    }
  }
  out.final_pose = pose;
  return out;
}

TEST(PersonYield, StandingHitTimeSeesOnlySweepsThatReachTheRobot) {
  PersonYield yield(webotFootprint(), YieldLimits{});
  // Head-on at 1 m/s from 3 m: the margin (0.15) is lost at about (3 - 0.22 - 0.25 - 0.15) s.
  const double t = yield.standingHitTime({{{3.0, 0.0}, {-1.0, 0.0}, 0.25}});
  EXPECT_NEAR(t, 2.38, 0.11);
  // Beside the robot, walking past: never.
  EXPECT_FALSE(std::isfinite(yield.standingHitTime({{{3.0, 0.9}, {-1.0, 0.0}, 0.25}})));
  // Walking away, or standing still 0.5 m ahead: never.
  EXPECT_FALSE(std::isfinite(yield.standingHitTime({{{1.0, 0.0}, {1.0, 0.0}, 0.25}})));
  EXPECT_FALSE(std::isfinite(yield.standingHitTime({{{0.9, 0.0}, {0.0, 0.0}, 0.25}})));
  // Crossing over the robot's place from the side at 0.6 m/s.
  EXPECT_TRUE(std::isfinite(yield.standingHitTime({{{0.0, 1.6}, {0.0, -0.6}, 0.25}})));
}

TEST(PersonYield, NobodyInTheWayMeansNoYield) {
  PersonYield yield(webotFootprint(), YieldLimits{});
  const YieldCommand c = yield.update({}, {{{3.0, 1.2}, {-1.0, 0.0}, 0.25}}, {}, 0.0, 0.0, {3, 0});
  EXPECT_FALSE(c.active);
  EXPECT_FALSE(yield.active());
}

class HeadOn : public ::testing::TestWithParam<std::tuple<double, double>> {};

// Someone who keeps walking straight at the robot, anywhere in the 0.4-1.2 m/s range and up
// to 0.3 m either side of its line: the robot gets out of the line in time.
TEST_P(HeadOn, TheRobotLeavesTheWalkersLineInTime) {
  const auto [speed, lateral] = GetParam();
  const Result r = run({{{3.6, lateral}, {-speed, 0.0}}});
  EXPECT_TRUE(r.yielded);
  EXPECT_GT(r.min_gap_m, 0.03) << "speed " << speed << " lateral " << lateral;
}

INSTANTIATE_TEST_SUITE_P(SpeedsAndSides, HeadOn,
                         ::testing::Combine(::testing::Values(0.4, 0.7, 1.0, 1.2),
                                            ::testing::Values(-0.3, 0.0, 0.3)));

TEST(PersonYield, SomeoneCrossingOverTheRobotsPlaceFromEitherSide) {
  for (const double side : {1.0, -1.0}) {
    for (const double speed : {0.4, 0.8, 1.2}) {
      const Result r = run({{{0.1, side * 2.4}, {0.0, -side * speed}}});
      EXPECT_TRUE(r.yielded);
      EXPECT_GT(r.min_gap_m, 0.03) << "side " << side << " speed " << speed;
    }
  }
}

TEST(PersonYield, APairSideBySideCrossingOverTheRobot) {
  for (const double speed : {0.5, 1.0}) {
    const Result r = run({{{0.0, 2.2}, {0.0, -speed}}, {{0.65, 2.2}, {0.0, -speed}}});
    EXPECT_TRUE(r.yielded);
    EXPECT_GT(r.min_gap_m, 0.03) << "speed " << speed;
  }
}

TEST(PersonYield, SomeoneFasterFromBehind) {
  const Result r = run({{{-2.8, 0.1}, {1.1, 0.0}}});
  EXPECT_TRUE(r.yielded);
  EXPECT_GT(r.min_gap_m, 0.03);
}

TEST(PersonYield, InACorridorTheRobotBacksAwayAlongIt) {
  // Walls 0.45 m from the robot's centre line: no room to step aside (the robot and a person
  // do not fit side by side). The robot backs away along the corridor, never into a wall;
  // faster than a walker at 0.3 m/s, it keeps ahead of them.
  PersonYield yield(webotFootprint(), YieldLimits{});
  std::vector<Eigen::Vector2d> walls;
  for (double x = -3.0; x <= 6.0; x += 0.05) {
    walls.emplace_back(x, 0.45);
    walls.emplace_back(x, -0.45);
  }
  const YieldCommand c =
      yield.update({}, {{{1.8, 0.0}, {-0.5, 0.0}, 0.25}}, walls, 0.0, 0.0, {3.0, 0.0});
  ASSERT_TRUE(c.active);
  // Along the corridor, away from the walker: backward, no sideways escape.
  EXPECT_LT(std::cos(c.escape.direction_rad), -0.95) << c.escape.direction_rad;
  EXPECT_LE(c.v_mps, 0.0);
  const Result r = run({{{2.5, 0.0}, {-0.3, 0.0}}}, 0.45, 6.0);
  EXPECT_GT(r.min_gap_m, 0.03);
  EXPECT_LT(r.final_pose.x_m, -0.5);
}

TEST(PersonYield, BadInputIsIgnored) {
  PersonYield yield(webotFootprint(), YieldLimits{});
  const double nan = std::nan("");
  const YieldCommand c =
      yield.update({}, {{{nan, 0.0}, {-1.0, 0.0}, 0.25}}, {{nan, nan}}, nan, 0.0, {nan, 0.0});
  EXPECT_FALSE(c.active);
  EXPECT_TRUE(std::isfinite(c.v_mps) && std::isfinite(c.w_radps));
}

}  // namespace
}  // namespace clickgo::nav
