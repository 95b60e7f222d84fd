/// @file test_local_grid.cpp
/// @brief The local grid (scans in, clearance), the grid search and the passages it finds, as
/// pure units on hand-made walls.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "clickgo/nav/local_grid.hpp"

namespace clickgo::nav {
namespace {

/// A wall from a to b (cells marked along it).
void wall(LocalGrid& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const int n = static_cast<int>((b - a).norm() / 0.01) + 1;
  for (int k = 0; k <= n; ++k)
    g.markOccupied(a + (b - a) * (static_cast<double>(k) / n), 0.05);
}

/// A room -1..5 x -2.5..2.5 with a wall across at x = wall_x_m, an opening of width_m centred
/// at y = centre_y_m; the wall turned by angle_rad about the opening's centre.
LocalGrid room(double width_m, double centre_y_m, double angle_rad = 0.0, double wall_x_m = 1.5) {
  LocalGrid g;
  g.reset({-1.0, -2.5}, {5.0, 2.5}, 0.05);
  const Eigen::Vector2d c(wall_x_m, centre_y_m);
  const Eigen::Vector2d u(-std::sin(angle_rad), std::cos(angle_rad));  // along the wall
  const double half = width_m / 2.0 + 0.05;  // the marked cells reach 5 cm into the opening
  wall(g, c + half * u, c + 4.0 * u);
  wall(g, c - half * u, c - 4.0 * u);
  g.computeClearance();
  return g;
}

double pathLength(const std::vector<Eigen::Vector2d>& path) {
  double len = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i)
    len += (path[i] - path[i - 1]).norm();
  return len;
}

TEST(LocalGrid, BadInputLeavesItEmptyAndQueriesSafe) {
  LocalGrid g;
  EXPECT_TRUE(g.empty());
  g.reset({0.0, 0.0}, {-1.0, 1.0}, 0.05);
  EXPECT_TRUE(g.empty());
  g.reset({0.0, 0.0}, {1.0, 1.0}, std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(g.empty());
  g.insertScan({0.0, 0.0}, {{1.0, 1.0}});
  g.computeClearance();
  EXPECT_EQ(g.clearanceAt({0.5, 0.5}), 0.0);
  EXPECT_TRUE(planPath(g, {0.1, 0.1}, {0.9, 0.9}, {}).empty());
  // A huge rectangle is capped, not allocated.
  g.reset({-1e4, -1e4}, {1e4, 1e4}, 0.05);
  EXPECT_FALSE(g.empty());
  EXPECT_LE(g.width() * g.height(), LocalGrid::kMaxCells + 2 * (g.width() + g.height()));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  g.insertScan({nan, 0.0}, {{1.0, 1.0}});
  g.insertScan({0.0, 0.0}, {{nan, 1.0}, {1e9, 1e9}});
  g.markOccupied({nan, nan}, 0.1);
  g.addPenalty({0.0, 0.0}, nan, 1.0);
  EXPECT_FALSE(g.nearestOccupied({0.0, 0.0}, nan, {0.0, 0.0}).has_value());
}

TEST(LocalGrid, ScansMarkTheirEndsAndFreeTheWayAgain) {
  LocalGrid g;
  g.reset({-1.0, -1.0}, {3.0, 1.0}, 0.05);
  std::vector<Eigen::Vector2d> pts;
  for (double y = -0.5; y <= 0.5; y += 0.02)
    pts.emplace_back(2.0, y);
  g.insertScan({0.0, 0.0}, pts);
  EXPECT_TRUE(g.occupiedAt({2.0, 0.0}));
  EXPECT_FALSE(g.occupiedAt({1.0, 0.0}));
  g.computeClearance();
  EXPECT_NEAR(g.clearanceAt({1.5, 0.0}), 0.5, 0.06);
  // The thing moved away: beams through it to a farther wall free its cells.
  std::vector<Eigen::Vector2d> far;
  for (double y = -0.5; y <= 0.5; y += 0.02)
    far.emplace_back(2.8, y);
  for (int k = 0; k < 8; ++k)
    g.insertScan({0.0, 0.0}, far);
  EXPECT_FALSE(g.occupiedAt({2.0, 0.0}));
  EXPECT_TRUE(g.occupiedAt({2.8, 0.0}));
}

TEST(LocalGrid, BeamsOnAPersonClearTheWayAndLeaveNoWall) {
  LocalGrid g;
  g.reset({-1.0, -1.0}, {3.0, 1.0}, 0.05);
  // A person stood at x = 2 (before the tracker knew): its front is a short wall.
  std::vector<Eigen::Vector2d> person;
  for (double y = -0.2; y <= 0.2; y += 0.02)
    person.emplace_back(2.0, y);
  for (int k = 0; k < 3; ++k)
    g.insertScan({0.0, 0.0}, person);
  ASSERT_TRUE(g.occupiedAt({2.0, 0.0}));
  // Now flagged as a person (it moves): the same beams free its cells and mark nothing,
  // the unflagged ones still hit.
  std::vector<Eigen::Vector2d> pts = person;
  std::vector<bool> flags(pts.size(), true);
  pts.emplace_back(1.0, 0.8);  // a wall point, not flagged
  flags.push_back(false);
  g.insertScan({0.0, 0.0}, pts, flags);
  EXPECT_FALSE(g.occupiedAt({2.0, 0.0}));
  EXPECT_FALSE(g.occupiedAt({2.0, 0.1}));
  EXPECT_FALSE(g.occupiedAt({1.5, 0.0}));
  EXPECT_TRUE(g.occupiedAt({1.0, 0.8}));
  // Flags of the wrong length are ignored (every beam marks its end).
  g.insertScan({0.0, 0.0}, person, std::vector<bool>(3, true));
  EXPECT_TRUE(g.occupiedAt({2.0, 0.0}));
}

TEST(PlanPath, GoesThroughAnOffsetDoorAndKeepsToItsMiddle) {
  const LocalGrid g = room(0.7, 0.45);
  const auto path = planPath(g, {0.0, 0.0}, {3.0, 0.0}, {});
  ASSERT_FALSE(path.empty());
  EXPECT_LT((path.front() - Eigen::Vector2d(0.0, 0.0)).norm(), 0.05);
  EXPECT_LT((path.back() - Eigen::Vector2d(3.0, 0.0)).norm(), 0.05);
  // Where it crosses the wall it is in the door, near its middle.
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (path[i - 1].x() < 1.5 && path[i].x() >= 1.5) {
      EXPECT_NEAR(path[i].y(), 0.45, 0.08);
    }
  }
  EXPECT_LT(pathLength(path), 4.0);
}

TEST(PlanPath, NoWayThroughADoorNarrowerThanTheRobotAndTheGapIsNamed) {
  const LocalGrid g = room(0.35, 0.0);
  PlanParams params;  // half width 0.2 + 0.04
  EXPECT_TRUE(planPath(g, {0.0, 0.0}, {3.0, 0.0}, params).empty());
  const auto gap = findNarrowGap(g, {0.0, 0.0}, {3.0, 0.0}, params);
  ASSERT_TRUE(gap.has_value());
  EXPECT_NEAR(gap->centre_m.x(), 1.5, 0.08);
  EXPECT_NEAR(gap->centre_m.y(), 0.0, 0.08);
  EXPECT_NEAR(gap->width_m, 0.35, 0.08);
  // A closed wall: no gap at all.
  LocalGrid closed;
  closed.reset({-1.0, -2.5}, {5.0, 2.5}, 0.05);
  wall(closed, {1.5, -2.5}, {1.5, 2.5});
  closed.computeClearance();
  EXPECT_FALSE(findNarrowGap(closed, {0.0, 0.0}, {3.0, 0.0}, params).has_value());
}

TEST(PlanPath, APenaltyOnOneDoorSendsTheWayThroughTheOther) {
  LocalGrid g;
  g.reset({-1.0, -2.5}, {5.0, 2.5}, 0.05);
  // Two doors of 0.8 m: centred at y = 0.6 and y = -1.2.
  wall(g, {1.5, 1.05}, {1.5, 2.5});
  wall(g, {1.5, -0.75}, {1.5, 0.15});
  wall(g, {1.5, -2.5}, {1.5, -1.65});
  g.computeClearance();
  auto crossingY = [](const std::vector<Eigen::Vector2d>& path) {
    for (std::size_t i = 1; i < path.size(); ++i) {
      if (path[i - 1].x() < 1.5 && path[i].x() >= 1.5)
        return path[i].y();
    }
    return 99.0;
  };
  const auto first = planPath(g, {0.0, 0.0}, {3.0, 0.0}, {});
  EXPECT_NEAR(crossingY(first), 0.6, 0.1);
  g.addPenalty({1.5, 0.6}, 0.3, 30.0);
  const auto second = planPath(g, {0.0, 0.0}, {3.0, 0.0}, {});
  EXPECT_NEAR(crossingY(second), -1.2, 0.1);
}

TEST(FindPassage, CentreAxisAndWidthOfAnAngledDoor) {
  const double angle = 0.6;  // about 34 deg
  const LocalGrid g = room(0.75, 0.3, angle);
  const auto path = planPath(g, {0.0, 0.0}, {3.0, 0.0}, {});
  ASSERT_FALSE(path.empty());
  const auto p = findPassage(g, path, 0.65, 4.0);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->centre_m.x(), 1.5, 0.06);
  EXPECT_NEAR(p->centre_m.y(), 0.3, 0.06);
  EXPECT_NEAR(p->width_m, 0.75, 0.08);
  // The axis is square to the wall, pointing the way the path goes.
  EXPECT_NEAR(std::atan2(p->axis.y(), p->axis.x()), angle, 0.12);
  EXPECT_GT(p->along_path_m, 1.0);
  // Not within the look-ahead: nothing.
  EXPECT_FALSE(findPassage(g, path, 0.65, 0.5).has_value());
  // Open space: no passage.
  LocalGrid open;
  open.reset({-1.0, -2.5}, {5.0, 2.5}, 0.05);
  open.computeClearance();
  const auto straight = planPath(open, {0.0, 0.0}, {3.0, 0.0}, {});
  ASSERT_FALSE(straight.empty());
  EXPECT_NEAR(pathLength(straight), 3.0, 0.05);
  EXPECT_FALSE(findPassage(open, straight, 0.65, 4.0).has_value());
}

TEST(FindPassage, TheDoorIsFoundWhenTheNarrowStretchBeginsBesideOneWall) {
  // The robot drives along a wall (0.3 m to its left, nothing on its right) towards a 0.9 m
  // door: one narrow stretch from the start into the door, narrowest beside the wall.
  LocalGrid g = room(0.9, 0.0);
  wall(g, {-1.0, 0.3}, {0.8, 0.3});
  g.computeClearance();
  std::vector<Eigen::Vector2d> path;
  for (double x = 0.0; x <= 3.0; x += 0.05)
    path.emplace_back(x, 0.0);
  ASSERT_LT(g.clearanceAt({0.5, 0.0}), g.clearanceAt({1.5, 0.0}));
  for (double x = 0.0; x <= 1.5; x += 0.05)
    ASSERT_LT(g.clearanceAt({x, 0.0}), 0.65) << "one stretch from the start into the door";
  // Its narrowest point (beside the wall, nothing on the right) is no passage; the two-sided
  // constriction further on is: between the wall's end and the door's right jamb.
  const auto p = findPassage(g, path, 0.65, 4.0);
  ASSERT_TRUE(p.has_value());
  EXPECT_GT(p->centre_m.x(), 0.9);
  EXPECT_LT(p->centre_m.x(), 1.6);
  EXPECT_GT(p->width_m, 0.5);
  EXPECT_LT(p->width_m, 1.0);
  EXPECT_GT(p->axis.x(), 0.5) << "across it the way the path goes";
}

TEST(FindPassage, AWallOnOneSideOnlyIsNoPassage) {
  LocalGrid g;
  g.reset({-1.0, -2.5}, {5.0, 2.5}, 0.05);
  wall(g, {-1.0, 0.45}, {5.0, 0.45});
  g.computeClearance();
  const auto path = planPath(g, {0.0, 0.0}, {3.0, 0.0}, {});
  ASSERT_FALSE(path.empty());
  EXPECT_FALSE(findPassage(g, path, 0.65, 4.0).has_value());
}

}  // namespace
}  // namespace clickgo::nav
