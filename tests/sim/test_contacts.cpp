/// @file test_contacts.cpp
/// @brief Contacts told apart (the robot moved into it / a person walked into the robot at
/// rest), the two kinds of simulated people, and the world-file keys that select them.

#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_support.hpp"

namespace clickgo::sim::test {
namespace {

Mover walker(double speed_mps, bool yields, std::vector<Eigen::Vector2d> path) {
  Mover m;
  m.speed_mps = speed_mps;
  m.yields = yields;
  m.path_m = std::move(path);
  return m;
}

TEST(Contacts, TheRobotDrivenIntoABoxAtSpeedMovedIntoIt) {
  World w = emptyWorld(10.0);
  w.obstacles.push_back(box(1.5, 0.0, 0.4, 0.4, 0.8));
  Simulator sim(w, webot(), {});
  sim.commandVelocity(0.3, 0.0);
  sim.step(8.0);
  ASSERT_TRUE(sim.collided());
  const auto moving = sim.firstContact(ContactKind::robot_moving);
  ASSERT_TRUE(moving);
  EXPECT_FALSE(sim.firstContact(ContactKind::robot_still));
  EXPECT_EQ(moving->what, "obstacle 0");
  EXPECT_NEAR(moving->v_mps, 0.3, 1e-9);
  EXPECT_GT(moving->v_mps, kStillSpeed_mps);
  EXPECT_EQ(sim.firstCollision()->kind, ContactKind::robot_moving);
}

TEST(Contacts, APersonWhoDoesNotYieldWalksIntoAStandingRobot) {
  for (const double speed : {0.4, 1.2}) {
    World w = emptyWorld(10.0);
    w.movers.push_back(walker(speed, false, {{0.0, 3.0}, {0.0, -3.0}}));  // across the robot
    Simulator sim(w, webot(), {});
    sim.step(8.0);  // the robot never moves
    ASSERT_TRUE(sim.collided()) << speed;
    const auto still = sim.firstContact(ContactKind::robot_still);
    ASSERT_TRUE(still) << speed;
    EXPECT_FALSE(sim.firstContact(ContactKind::robot_moving)) << speed;
    EXPECT_EQ(still->what, "mover 0");
    EXPECT_EQ(still->v_mps, 0.0);
    EXPECT_LE(still->approach_mps, kApproachSpeed_mps);
    EXPECT_EQ(sim.truePose().x_m, 0.0);
  }
}

TEST(Contacts, APersonStepsIntoARobotCreepingTowardItTheRobotMoved) {
  // Head-on: the person's step makes the contact, but the robot was driving toward it (slower
  // than the still speed): that counts as the robot moving into the person.
  World w = emptyWorld(10.0);
  w.movers.push_back(walker(0.5, false, {{3.0, 0.0}, {-3.0, 0.0}}));
  Simulator sim(w, webot(), {});
  sim.commandVelocity(0.04, 0.0);
  sim.step(8.0);
  ASSERT_TRUE(sim.collided());
  const auto moving = sim.firstContact(ContactKind::robot_moving);
  ASSERT_TRUE(moving);
  EXPECT_EQ(moving->what, "mover 0");
  EXPECT_LT(moving->v_mps, kStillSpeed_mps);
  EXPECT_NEAR(moving->approach_mps, 0.04, 0.005);
  EXPECT_FALSE(sim.firstContact(ContactKind::robot_still));
}

/// Mean speed of a mover over [t0, t1] along its straight path.
double meanSpeed(Simulator& sim, double t0, double t1) {
  sim.step(t0 - sim.time_s());
  const Eigen::Vector2d a = sim.moverPositions()[0];
  sim.step(t1 - t0);
  return (sim.moverPositions()[0] - a).norm() / (t1 - t0);
}

TEST(Contacts, AYieldingPersonStopsShortOfAStandingRobotInItsWay) {
  World w = emptyWorld(10.0);
  // Walks along -x toward the robot standing at the origin.
  w.movers.push_back(walker(1.0, true, {{5.0, 0.0}, {-5.0, 0.0}}));
  Simulator sim(w, webot(), {});
  EXPECT_NEAR(meanSpeed(sim, 0.0, 2.0), 1.0, 1e-6);  // far: full speed
  const double slowing = meanSpeed(sim, 3.5, 4.5);
  EXPECT_LT(slowing, 0.8);  // slows down as it comes close
  EXPECT_GT(slowing, 0.05);
  sim.step(6.0 - sim.time_s());  // stopped (since about 5.2 s)
  const double x = sim.moverPositions()[0].x();
  const double gap = x - 0.25 - webot().footprint_m[0].x();
  EXPECT_GT(gap, kYieldStop_m - 0.1) << "stops short of the robot";
  EXPECT_LE(gap, kYieldStop_m + 1e-9);
  sim.step(0.5);
  EXPECT_EQ(sim.moverPositions()[0].x(), x);
  EXPECT_FALSE(sim.collided());
}

TEST(Contacts, AYieldingPersonWaitsForARobotCrossingItsWayThenGoesOn) {
  // The robot drives across the person's path at x = 1.2 m; the person walks -x along y = 0.
  const auto world = [](bool yields) {
    World w = emptyWorld(10.0);
    w.start = {1.2, -1.2, core::kPi / 2};
    w.movers.push_back(walker(0.8, yields, {{5.0, 0.0}, {-5.0, 0.0}}));
    return w;
  };
  Simulator yielding(world(true), webot(), {});
  Simulator walking(world(false), webot(), {});
  yielding.commandVelocity(0.3, 0.0);
  walking.commandVelocity(0.3, 0.0);
  double slowest_mps = 1.0, last_x = 5.0;
  bool turned_back = false;
  for (int i = 0; i < 100; ++i) {  // 10 s
    yielding.step(0.1);
    walking.step(0.1);
    const double x = yielding.moverPositions()[0].x();
    slowest_mps = std::min(slowest_mps, (last_x - x) / 0.1);
    turned_back = turned_back || x > last_x + 1e-9;
    last_x = x;
  }
  EXPECT_LT(slowest_mps, 0.05) << "it stopped while the robot was in its way";
  EXPECT_FALSE(turned_back);
  EXPECT_FALSE(yielding.collided());
  EXPECT_LT(last_x, 0.5) << "it went on once the way was clear";
  EXPECT_TRUE(walking.collided()) << "the one that walks on meets the crossing robot";
}

TEST(Contacts, OnlyARobotInTheWayMakesAYieldingPersonStop) {
  const auto crossing = [](bool yields) {
    World w = emptyWorld(10.0);
    w.movers.push_back(walker(0.8, yields, {{1.0, 3.0}, {1.0, -3.0}}));
    return w;
  };
  Simulator on(crossing(false), webot(), {});
  Simulator yielding(crossing(true), webot(), {});
  // The robot stands facing +x at the origin, its front at x = 0.22 m, the path at x = 1 m:
  // it is not in the person's way, so both kinds walk past at full speed.
  EXPECT_NEAR(meanSpeed(on, 0.0, 6.0), 0.8, 1e-6);
  EXPECT_NEAR(meanSpeed(yielding, 0.0, 6.0), 0.8, 1e-6);
  // Now a robot in its way: one that walks on touches it, one that yields does not.
  const auto blocking = [](bool yields) {
    World w = emptyWorld(10.0);
    w.start = {0.6, 0.0, core::kPi / 2};  // across the path
    w.movers.push_back(walker(0.8, yields, {{0.6, 3.0}, {0.6, -3.0}}));
    return w;
  };
  Simulator hits(blocking(false), webot(), {});
  Simulator waits(blocking(true), webot(), {});
  hits.step(5.0);
  waits.step(5.0);
  EXPECT_TRUE(hits.firstContact(ContactKind::robot_still));
  EXPECT_FALSE(waits.collided());
  EXPECT_GT(waits.moverPositions()[0].y(), hits.moverPositions()[0].y() + 0.1);
}

TEST(Contacts, PeopleStandAtTheEndsOfTheirPathForPauseS) {
  World w = emptyWorld(10.0);
  Mover m = walker(1.0, false, {{3.0, 0.0}, {3.0, 2.0}});
  m.pause_s = 1.5;
  w.movers.push_back(m);
  Simulator sim(w, webot(), {});
  sim.step(2.5);  // reached (3, 2) at 2 s, stands until 3.5 s
  EXPECT_TRUE(sim.moverPositions()[0].isApprox(Eigen::Vector2d(3.0, 2.0)));
  sim.step(1.5);  // walked back 0.5 m
  EXPECT_NEAR(sim.moverPositions()[0].y(), 1.5, 0.02);
}

TEST(WorldFile, YieldsAndPauseKeysAreReadAndChecked) {
  const std::string base =
      "bounds_m: [-5, 5, -5, 5]\nstart: {x_m: 0, y_m: 0}\nmovers:\n"
      "  - {speed_mps: 0.8, path_m: [[3, -2], [3, 2]]";
  const World plain = loadWorld(writeTemp(base + "}\n"));
  EXPECT_FALSE(plain.movers[0].yields);
  EXPECT_EQ(plain.movers[0].pause_s, 0.0);
  const World yielding = loadWorld(writeTemp(base + ", yields: true, pause_s: 2.5}\n"));
  EXPECT_TRUE(yielding.movers[0].yields);
  EXPECT_EQ(yielding.movers[0].pause_s, 2.5);
  for (const std::string bad : {", yields: maybe}", ", yields: 1}", ", yields: [true]}",
                                ", pause_s: -1}", ", yield: true}"}) {
    try {
      loadWorld(writeTemp(base + bad + "\n"));
      ADD_FAILURE() << "accepted " << bad;
    } catch (const core::ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("movers[0]."), std::string::npos) << what;
    }
  }
}

TEST(WorldFile, AWorldWrittenAsYamlReadsBackTheSame) {
  const World w = loadWorld(worldPath("office"));
  World with = w;
  with.movers[0].yields = true;
  with.movers[0].pause_s = 1.25;
  const World back = loadWorldText(worldToYaml(with, {"a comment"}), "back.yaml");
  EXPECT_EQ(back.name, with.name);
  EXPECT_EQ(back.bounds_m, with.bounds_m);
  ASSERT_EQ(back.obstacles.size(), with.obstacles.size());
  for (std::size_t i = 0; i < back.obstacles.size(); ++i) {
    EXPECT_EQ(back.obstacles[i].polygon(), with.obstacles[i].polygon()) << i;
    EXPECT_EQ(back.obstacles[i].height_m, with.obstacles[i].height_m) << i;
  }
  ASSERT_EQ(back.movers.size(), 1u);
  EXPECT_TRUE(back.movers[0].yields);
  EXPECT_EQ(back.movers[0].pause_s, 1.25);
  EXPECT_EQ(back.movers[0].path_m, with.movers[0].path_m);
  EXPECT_EQ(back.floor_marks.size(), with.floor_marks.size());
  EXPECT_NEAR(back.goal.x_m, with.goal.x_m, 1e-12);
  EXPECT_EQ(back.timeout_s, with.timeout_s);
  EXPECT_THROW(loadWorldText("bounds_m: [0, 1", "broken.yaml"), core::ConfigError);
  EXPECT_THROW(loadWorldText("", "empty.yaml"), core::ConfigError);
}

}  // namespace
}  // namespace clickgo::sim::test
