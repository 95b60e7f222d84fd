/// @file test_people_sim.cpp
/// @brief Giving way to people who keep walking, with the real simulator, tracker, MRPT
/// navigator and safety supervisor (clickgo-bench's trial): a walker coming head-on along the
/// robot's line, who walks into whatever stands in the way, is let past (the robot leaves the
/// line) and the robot then arrives, with no contact of either kind. With --give-way
/// (ControllerConfig::give_way), which is off by default: see docs/FIGURES.md, "Giving way"
/// (a walker at 0.6 m/s who comes back from behind still walks into it).

#include <gtest/gtest.h>

#include "clickgo/bench/runner.hpp"
#include "nav_fixture.hpp"

namespace clickgo::nav {
namespace {

/// A 6 x 6 m room; the goal 3 m ahead; a person who does not yield walks from 4.3 m ahead,
/// `lateral_m` to the side of the robot's line, back along it to behind the robot's start
/// (and back and forth from then on) at `speed_mps`.
sim::World headOnWorld(double speed_mps, double lateral_m) {
  sim::World w;
  w.name = "head_on_walker";
  w.bounds_m = {-1.5, 5.0, -3.0, 3.0};
  w.start = {0.0, 0.0, 0.0};
  w.goal = {3.0, 0.0, 0.0};
  w.has_goal = true;
  w.timeout_s = 60.0;
  sim::Mover m;
  m.speed_mps = speed_mps;
  m.yields = false;
  m.path_m = {{4.3, lateral_m}, {-1.0, lateral_m}};
  w.movers.push_back(m);
  return w;
}

struct Case {
  double speed_mps;
  double lateral_m;
};

class HeadOnWalker : public ::testing::TestWithParam<Case> {};

TEST_P(HeadOnWalker, TheRobotGetsOutOfTheWayThenArrives) {
  const Case c = GetParam();
  bench::RunOptions o;
  o.noise = sim::NoiseKind::realistic;
  o.seed = 3;
  o.give_way = true;
  const bench::TrialResult r =
      bench::runTrial(headOnWorld(c.speed_mps, c.lateral_m), test::webot(), o, 0);
  SCOPED_TRACE("walker at " + std::to_string(c.speed_mps) + " m/s, " + std::to_string(c.lateral_m) +
               " m to the side");
  EXPECT_FALSE(r.contact_robot_moving) << r.reason;
  EXPECT_FALSE(r.contact_robot_still) << r.reason;
  EXPECT_EQ(r.final_state, "arrived") << r.reason;
  EXPECT_TRUE(r.success) << r.reason;
  EXPECT_LT(r.posError(), 0.1);
  // It did leave the straight line: its path is longer than the 3 m straight way.
  EXPECT_GT(r.path_m, 3.4);
}

INSTANTIATE_TEST_SUITE_P(NonYielding, HeadOnWalker,
                         ::testing::Values(Case{0.7, 0.25}, Case{1.0, -0.2}));

}  // namespace
}  // namespace clickgo::nav
