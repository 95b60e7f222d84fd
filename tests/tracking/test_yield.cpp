// The tracker's predictions in the safety governor, closed loop: a robot driving straight at
// full speed yields to a person crossing its way and goes on once the way is clear.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "clickgo/safety/velocity_governor.hpp"
#include "clickgo/tracking/people_tracker.hpp"
#include "scene_scan.hpp"

using namespace clickgo;
using namespace clickgo::tracking;
using namespace clickgo::tracking::test;

namespace {

core::Polygon2D footprint() {
  return {{0.25, 0.22}, {-0.25, 0.22}, {-0.25, -0.22}, {0.25, -0.22}};
}

struct Outcome {
  double min_gap_m = 1e9;  ///< nearest the person's disc came to the robot's outline
  double final_x_m = 0.0;
  double speed_at_min_gap_mps = 0.0;
  bool touched = false;
  bool moved_into = false;  ///< driving faster than 0.05 m/s when they first touched
};

/// The robot drives along +x at 0.4 m/s when allowed; a person (r 0.25 m) walks across
/// x = cross_x_m at speed_mps from y = -2.5 and keeps walking whatever happens.
Outcome run(bool predict, double cross_x_m, double speed_mps) {
  PeopleTracker tracker;
  safety::GovernorConfig gc;
  gc.max_speed_mps = 0.4;
  gc.max_accel_mps2 = 0.5;
  safety::VelocityGovernor governor(footprint(), gc);
  std::mt19937 rng(11);
  Outcome out;
  double x = 0.0, v = 0.0;
  const double dt = 0.05;
  for (int k = 0; k < 300; ++k) {
    const double t = dt * k;
    const Eigen::Vector2d person(cross_x_m, -2.5 + speed_mps * t);
    const core::Pose2D robot{x, 0.0, 0.0};
    if (k % 2 == 0) {  // 10 Hz lidar
      Scene scene;
      scene.circles.push_back({person, 0.25});
      const agent::LidarScan scan = castScan(scene, robot, t, rng);
      governor.setScan(scan);
      tracker.update(scan, robot);
    }
    std::vector<safety::MovingDisc> people;
    if (predict) {
      for (const auto& p : tracker.predicted(robot, t))
        people.push_back({p.position_m, p.velocity_mps, p.radius_m});
    }
    governor.setPeople(people);
    const safety::GovernedCommand c = governor.govern(0.4, 0.0, t);
    v = c.v_mps;
    x += v * dt;
    // Gap between the person's disc and the robot's rectangle.
    const double dx = std::max({x - 0.25 - person.x(), person.x() - (x + 0.25), 0.0});
    const double dy = std::max({-0.22 - person.y(), person.y() - 0.22, 0.0});
    const double gap = std::hypot(dx, dy) - 0.25;
    if (gap < 0.0 && !out.touched) {  // (the test's person walks on through the robot)
      out.touched = true;
      out.moved_into = std::abs(v) > 0.05;
    }
    if (gap < out.min_gap_m) {
      out.min_gap_m = gap;
      out.speed_at_min_gap_mps = v;
    }
  }
  out.final_x_m = x;
  return out;
}

}  // namespace

// A person crossing 1.8 m ahead is seen in time: the robot stops short of their way. At
// 1.2 m ahead and 0.4 m/s the robot is already in their way when the 1.5 s prediction first
// shows the meeting; it then stands still (the person walks into a robot at rest): it is
// never the robot that moves into the person.
TEST(Yield, TheRobotStopsShortOfACrossingPersonAndGoesOnAfter) {
  for (const double cross_x : {1.2, 1.8}) {
    for (const double speed : {0.4, 0.8, 1.2}) {
      const Outcome o = run(true, cross_x, speed);
      EXPECT_FALSE(o.moved_into) << "person at " << speed << " m/s, x = " << cross_x;
      if (cross_x > 1.5) {  // seen in time to stop short of the crossing line
        EXPECT_GT(o.min_gap_m, 0.05) << "person at " << speed << " m/s, x = " << cross_x;
      }
      EXPECT_GT(o.final_x_m, 4.0) << "went on once the person had passed, " << speed << " m/s";
    }
  }
}

TEST(Yield, WithoutPredictionTheSameRobotMeetsThePerson) {
  // The control case: the governor alone sees the person only where it is now, so the robot
  // drives into its way (the person walks into its side). This is what prediction is for.
  const Outcome o = run(false, 1.2, 0.8);
  EXPECT_LT(o.min_gap_m, 0.0);
  EXPECT_GT(o.speed_at_min_gap_mps, 0.05) << "the robot was still driving";
  EXPECT_TRUE(o.moved_into);
}
