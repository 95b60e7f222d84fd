// PeopleTracker on scans ray-cast from simple scenes: walls, a chair leg, people walking.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "clickgo/tracking/people_tracker.hpp"
#include "scene_scan.hpp"

using namespace clickgo;
using namespace clickgo::tracking;

namespace {

using namespace clickgo::tracking::test;

Scene corridor() {
  Scene s;
  s.walls = {{{-2.0, -1.5}, {8.0, -1.5}}, {{-2.0, 1.5}, {8.0, 1.5}}};
  return s;
}

}  // namespace

TEST(PeopleTracker, APersonCrossingIsMovingWithItsVelocityAndPredictedAlongItsPath) {
  PeopleTracker tracker;
  std::mt19937 rng(1);
  const core::Pose2D robot{0.0, 0.0, 0.0};
  const Eigen::Vector2d start(2.0, -1.2), velocity(0.0, 0.8);
  for (int k = 0; k <= 15; ++k) {
    const double t = 0.1 * k;
    Scene scene = corridor();
    scene.circles.push_back({start + velocity * t, 0.22});
    tracker.update(castScan(scene, robot, t, rng), robot);
  }
  const auto moving = tracker.movingTracks();
  ASSERT_EQ(moving.size(), 1u) << "one person, the corridor walls are not tracked";
  EXPECT_NEAR(moving[0].velocity_mps.x(), 0.0, 0.1);
  EXPECT_NEAR(moving[0].velocity_mps.y(), 0.8, 0.1);
  // Predicted at constant velocity, it is where it will be in 1 s (y = 0.0 + ...), walking on.
  const auto people = tracker.predicted(robot, 1.5);
  ASSERT_EQ(people.size(), 1u);
  const Eigen::Vector2d in_1s = start + velocity * 2.5;
  EXPECT_LT((people[0].position_m + people[0].velocity_mps * 1.0 - in_1s).norm(), 0.35);
  EXPECT_GT(people[0].velocity_mps.y(), 0.5);
  EXPECT_GE(people[0].radius_m, 0.25);
}

TEST(PeopleTracker, StaticThingsNeverMoveWhileTheRobotDrivesPastThem) {
  PeopleTracker tracker;
  std::mt19937 rng(2);
  Scene scene = corridor();
  scene.circles = {{{2.0, 0.8}, 0.2}, {{3.5, -0.9}, 0.05}, {{5.0, 0.3}, 0.3}};  // chair, leg, bin
  scene.walls.push_back({{4.0, 1.5}, {4.0, 0.9}});                              // a door jamb's end
  for (int k = 0; k <= 80; ++k) {
    const double t = 0.1 * k;
    const core::Pose2D robot{0.4 * t, 0.05 * std::sin(t), 0.1 * std::sin(0.7 * t)};
    tracker.update(castScan(scene, robot, t, rng), robot);
    ASSERT_TRUE(tracker.movingTracks().empty()) << "at t = " << t;
  }
  EXPECT_FALSE(tracker.tracks().empty()) << "the small static things are tracked, not moving";
}

TEST(PeopleTracker, DoorJambsNeverMoveWhileTheRobotDrivesThroughTheDoor) {
  // The walls beside a 0.9 m door, seen at grazing angles from close by: the visible piece of
  // each wall changes every scan, and must not read as someone walking.
  for (const double thickness_m : {0.0, 0.1}) {
    PeopleTracker tracker;
    std::mt19937 rng(7);
    Scene scene;
    for (const double x : {1.0, 1.0 + thickness_m}) {
      scene.walls.push_back({{x, 0.45}, {x, 3.0}});
      scene.walls.push_back({{x, -3.0}, {x, -0.45}});
    }
    scene.walls.push_back({{1.0, 0.45}, {1.0 + thickness_m, 0.45}});
    scene.walls.push_back({{1.0, -0.45}, {1.0 + thickness_m, -0.45}});
    for (int k = 0; k <= 60; ++k) {
      const double t = 0.1 * k;
      const core::Pose2D robot{-1.0 + 0.4 * t, 0.03 * std::sin(2.0 * t), 0.05 * std::sin(t)};
      tracker.update(castScan(scene, robot, t, rng), robot);
      ASSERT_TRUE(tracker.movingTracks().empty()) << "at t = " << t << ", wall " << thickness_m;
    }
  }
}

TEST(PeopleTracker, APersonWhoStopsIsNoLongerPredictedAhead) {
  PeopleTracker tracker;
  std::mt19937 rng(3);
  const core::Pose2D robot{0.0, 0.0, 0.0};
  Eigen::Vector2d p(2.0, -1.2);
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.1 * k;
    if (t < 1.5)
      p.y() += 0.08;  // 0.8 m/s, then stands
    Scene scene = corridor();
    scene.circles.push_back({p, 0.22});
    tracker.update(castScan(scene, robot, t, rng), robot);
    if (k == 14) {
      EXPECT_EQ(tracker.movingTracks().size(), 1u);
    }
  }
  EXPECT_TRUE(tracker.movingTracks().empty());
  // Still a person for a while (it may walk on), but predicted where it stands.
  for (const auto& person : tracker.predicted(robot, 4.0))
    EXPECT_LT(person.velocity_mps.norm(), 0.1);
  EXPECT_TRUE(tracker.predicted(robot, 8.0).empty()) << "not moving for over 3 s";
}

TEST(PeopleTracker, TwoPeopleHeadOnKeepTheirOwnTracks) {
  PeopleTracker tracker;
  std::mt19937 rng(4);
  const core::Pose2D robot{0.0, 0.0, 0.0};
  for (int k = 0; k <= 12; ++k) {
    const double t = 0.1 * k;
    Scene scene = corridor();
    scene.circles.push_back({{1.5 + 0.7 * t, 0.6}, 0.22});
    scene.circles.push_back({{4.5 - 0.7 * t, -0.6}, 0.22});
    tracker.update(castScan(scene, robot, t, rng), robot);
  }
  const auto moving = tracker.movingTracks();
  ASSERT_EQ(moving.size(), 2u);
  const Track& a = moving[0].position_m.y() > 0 ? moving[0] : moving[1];
  const Track& b = moving[0].position_m.y() > 0 ? moving[1] : moving[0];
  EXPECT_NEAR(a.velocity_mps.x(), 0.7, 0.15);
  EXPECT_NEAR(b.velocity_mps.x(), -0.7, 0.15);
}

TEST(PeopleTracker, PredictionsAreInTheBaseFrameOfTheRobotNow) {
  PeopleTracker tracker;
  std::mt19937 rng(5);
  for (int k = 0; k <= 15; ++k) {
    const double t = 0.1 * k;
    Scene scene = corridor();
    scene.circles.push_back({{3.0, -1.0 + 0.6 * t}, 0.22});
    tracker.update(castScan(scene, {0.0, 0.0, 0.0}, t, rng), {0.0, 0.0, 0.0});
  }
  ASSERT_EQ(tracker.movingTracks().size(), 1u);
  const auto at_origin = tracker.predicted({0.0, 0.0, 0.0}, 1.5);
  const auto moved = tracker.predicted({1.0, 0.0, M_PI / 2}, 1.5);
  ASSERT_EQ(at_origin.size(), 1u);
  ASSERT_EQ(moved.size(), 1u);
  // Odometry point (x, y) seen from (1, 0, 90°): (y, -(x - 1)); directions turn by -90°.
  EXPECT_NEAR(moved[0].position_m.x(), at_origin[0].position_m.y(), 1e-9);
  EXPECT_NEAR(moved[0].position_m.y(), -(at_origin[0].position_m.x() - 1.0), 1e-9);
  EXPECT_NEAR(moved[0].velocity_mps.x(), at_origin[0].velocity_mps.y(), 1e-9);
  EXPECT_NEAR(moved[0].velocity_mps.y(), -at_origin[0].velocity_mps.x(), 1e-9);
}

TEST(PeopleTracker, BadInputIsIgnored) {
  PeopleTracker tracker;
  agent::LidarScan bad;
  tracker.update(bad, {0.0, 0.0, 0.0});  // empty
  bad.ranges_m.assign(360, 1.0f);
  bad.angle_increment_rad = std::numeric_limits<double>::quiet_NaN();
  tracker.update(bad, {0.0, 0.0, 0.0});
  bad.angle_increment_rad = 0.0;
  tracker.update(bad, {0.0, 0.0, 0.0});
  bad.angle_increment_rad = 0.01;
  bad.stamp_s = std::numeric_limits<double>::infinity();
  tracker.update(bad, {0.0, 0.0, 0.0});
  bad.stamp_s = 1.0;
  tracker.update(bad, {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0});
  EXPECT_TRUE(tracker.tracks().empty());
  EXPECT_TRUE(tracker.predicted({0.0, 0.0, 0.0}, std::numeric_limits<double>::quiet_NaN()).empty());
  // Random ranges, repeated and backward stamps: bounded, no crash.
  std::mt19937 rng(6);
  std::uniform_real_distribution<float> r(0.05f, 7.0f);
  for (int k = 0; k < 200; ++k) {
    agent::LidarScan s;
    s.stamp_s = 0.1 * (k % 50);
    s.angle_increment_rad = 2.0 * M_PI / 360.0;
    s.angle_min_rad = -M_PI;
    for (int i = 0; i < 360; ++i)
      s.ranges_m.push_back(r(rng));
    tracker.update(s, {0.0, 0.0, 0.0});
    EXPECT_LE(tracker.tracks().size(), 360u);
  }
}

TEST(PeopleTracker, PersonBeamsAreTheBeamsOfAMovingOrRecentlyMovingPerson) {
  PeopleTracker tracker;
  std::mt19937 rng(11);
  const core::Pose2D robot{0.0, 0.0, 0.0};
  Scene scene = corridor();
  scene.circles = {{{3.5, 0.8}, 0.2}};  // a chair: tracked, never moving
  // A person walks from (2, -1.2) to (2, 0) in 1.5 s, then stands in the middle for 4 s.
  Eigen::Vector2d person(2.0, -1.2);
  auto beamsOn = [&](const std::vector<bool>& flags, const agent::LidarScan& scan,
                     const Eigen::Vector2d& c) {
    int on = 0, off = 0;
    for (std::size_t i = 0; i < flags.size(); ++i) {
      if (!flags[i])
        continue;
      const double a = scan.angle_rad(i), r = scan.ranges_m[i];
      const Eigen::Vector2d p(r * std::cos(a), r * std::sin(a));
      ((p - c).norm() < 0.35 ? on : off)++;
    }
    return std::pair<int, int>(on, off);
  };
  double t = 0.0;
  agent::LidarScan scan;
  for (int k = 0; k <= 15; ++k, t += 0.1) {
    scene.circles.resize(1);
    scene.circles.push_back({person + Eigen::Vector2d(0.0, 0.08 * k), 0.22});
    scan = castScan(scene, robot, t, rng);
    tracker.update(scan, robot);
  }
  person = scene.circles.back().centre;
  std::vector<bool> flags = tracker.personBeams(scan.stamp_s);
  ASSERT_EQ(flags.size(), scan.ranges_m.size());
  auto [on, off] = beamsOn(flags, scan, person);
  EXPECT_GE(on, 5) << "the person's returns (about 12 beams at 2 m)";
  EXPECT_EQ(off, 0) << "neither the chair nor the walls";
  EXPECT_TRUE(tracker.personBeams(scan.stamp_s - 0.1).empty()) << "only the last scan";
  // Standing still: still a person for recent_moving_s, then part of the scene again.
  bool flagged_at_2s = false, flagged_at_4s = true;
  for (const double t_end = t + 4.0; t < t_end; t += 0.1) {
    scan = castScan(scene, robot, t, rng);
    tracker.update(scan, robot);
    flags = tracker.personBeams(scan.stamp_s);
    const bool flagged = !flags.empty() && beamsOn(flags, scan, person).first > 0;
    if (std::abs(t - (t_end - 2.0)) < 0.05)
      flagged_at_2s = flagged;
    flagged_at_4s = flagged;
  }
  EXPECT_TRUE(flagged_at_2s) << "stopped 2 s ago";
  EXPECT_FALSE(flagged_at_4s) << "stopped 4 s ago (recent_moving_s = 3 s)";
}

TEST(PeopleTracker, PersonBeamsOfBadInputAreEmpty) {
  PeopleTracker tracker;
  EXPECT_TRUE(tracker.personBeams(0.0).empty());
  EXPECT_TRUE(tracker.personBeams(std::numeric_limits<double>::quiet_NaN()).empty());
  agent::LidarScan bad;
  bad.stamp_s = 1.0;
  tracker.update(bad, {0.0, 0.0, 0.0});  // no beams
  EXPECT_TRUE(tracker.personBeams(1.0).empty());
}
