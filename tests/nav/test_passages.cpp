/// @file test_passages.cpp
/// @brief Through doors with the real simulator and the real MRPT navigator: seeded doors-suite
/// trials (narrow, angled, off the line, right after a turn) arrive without contact, and a
/// wall without a usable opening fails with a reason that names what blocked.

#include <gtest/gtest.h>

#include "clickgo/bench/suite.hpp"
#include "nav_fixture.hpp"

namespace clickgo::nav {
namespace {

struct Case {
  int trial;
  const char* what;
};

class DoorsSuiteTrial : public ::testing::TestWithParam<Case> {};

// Seed 1 of `clickgo-bench --suite doors`: trial 3 (0.72 m, wall at 34.5 deg, right after a
// turn), 11 (0.78 m, -39 deg), 20 (0.71 m, 35 deg, after a turn), 28 (0.67 m, 0.29 m off the
// line). Before the passage guide the reactive navigator got stuck in front of such doors.
TEST_P(DoorsSuiteTrial, ArrivesThroughTheDoorWithoutContact) {
  const Case c = GetParam();
  bench::RunOptions o;
  o.noise = sim::NoiseKind::realistic;
  o.seed = 1;
  const bench::FamilyRun run = bench::runFamily("doors", test::webot(), o, 30, c.trial, "");
  ASSERT_EQ(run.trials.size(), 1u);
  const bench::TrialResult& r = run.trials[0];
  SCOPED_TRACE(std::string(c.what) + ": " + run.worlds[0].params.dump());
  EXPECT_EQ(r.final_state, "arrived") << r.reason;
  EXPECT_TRUE(r.success) << r.reason;
  EXPECT_FALSE(r.collided);
  EXPECT_LT(r.posError(), 0.1);
}

INSTANTIATE_TEST_SUITE_P(Seed1, DoorsSuiteTrial,
                         ::testing::Values(Case{3, "after a turn, angled"}, Case{11, "angled"},
                                           Case{20, "narrow, after a turn"},
                                           Case{28, "narrow, off the line"}));

/// A room with a wall across it at x = 1.5 and an opening of `door_m` (none when 0) at y = 0.
sim::World wallWithDoor(double door_m) {
  sim::World w;
  w.name = "passage_test";
  w.bounds_m = {-1.5, 4.5, -2.5, 2.5};
  auto piece = [&](double y0, double y1) {
    sim::Obstacle o;
    o.type = sim::Obstacle::Type::wall;
    o.from_m = {1.5, y0};
    o.to_m = {1.5, y1};
    o.thickness_m = 0.1;
    o.height_m = 2.0;
    w.obstacles.push_back(o);
  };
  if (door_m > 0.0) {
    piece(-2.5, -door_m / 2.0);
    piece(door_m / 2.0, 2.5);
  } else {
    piece(-2.5, 2.5);
  }
  w.start = {0.0, 0.0, 0.0};
  w.goal = {3.0, 0.0, 0.0};
  w.has_goal = true;
  w.timeout_s = 90.0;
  return w;
}

std::string failureOf(const sim::World& w) {
  test::SimRig rig(w, sim::NoiseKind::realistic, 3);
  for (int i = 0; i < 10; ++i)
    rig.cycle();
  const GoalResult g = rig.controller.submitGoalOdom(1, {3.0, 0.0, 0.0}, true);
  EXPECT_TRUE(g.accepted) << g.message;
  EXPECT_EQ(rig.runUntilDone(90.0), NavState::failed);
  EXPECT_FALSE(rig.simulator.collided());
  return rig.controller.status().reason;
}

TEST(Passages, ADoorNarrowerThanTheRobotFailsNamingTheDoor) {
  const std::string reason = failureOf(wallWithDoor(0.32));
  EXPECT_EQ(reason.rfind("blocked: ", 0), 0u) << reason;
  // The door's face is at x = 1.45 (a 0.1 m wall at 1.5), its centre at y = 0.
  EXPECT_NE(reason.find("the door at (1.4"), std::string::npos) << reason;
  EXPECT_NE(reason.find(", 0.0"), std::string::npos) << reason;
  EXPECT_NE(reason.find("is narrower than the robot"), std::string::npos) << reason;
}

TEST(Passages, AWallWithoutOpeningFailsSayingSo) {
  const std::string reason = failureOf(wallWithDoor(0.0));
  EXPECT_EQ(reason, "blocked: no opening found in the wall ahead");
}

}  // namespace
}  // namespace clickgo::nav
