/// @file test_worlds.cpp
/// @brief The shipped worlds: they load, the robot starts free, they are what the paper's
/// experiments describe, and the goal mark is visible from the start (the operator can click
/// it) — except in wall_click, where the wall hides it on purpose.

#include <gtest/gtest.h>

#include <filesystem>

#include "clickgo/core/goal_check.hpp"
#include "sim_test_support.hpp"

namespace clickgo::sim::test {
namespace {

std::vector<std::string> allWorldFiles() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(resourceDir() + "/worlds")) {
    if (e.path().extension() == ".yaml") {
      out.push_back(e.path().string());
    }
  }
  return out;
}

bool goalMarkVisible(const Simulator& sim, const cv::Mat& img) {
  const World& w = sim.world();
  const auto px = sim.truePixelOf({w.goal.x_m, w.goal.y_m});
  if (!px) {
    return false;
  }
  const cv::Vec3b c =
      img.at<cv::Vec3b>(static_cast<int>(std::lround(px->v)), static_cast<int>(std::lround(px->u)));
  for (const FloorMark& m : w.floor_marks) {
    if (c[2] == m.color_rgb[0] && c[1] == m.color_rgb[1] && c[0] == m.color_rgb[2]) {
      return true;
    }
  }
  return false;
}

TEST(Worlds, EveryShippedWorldLoadsAndStartsFree) {
  const auto files = allWorldFiles();
  EXPECT_GE(files.size(), 9u);
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    World w;
    ASSERT_NO_THROW(w = loadWorld(f));
    EXPECT_TRUE(w.has_goal);
    SimOptions o;
    o.render_camera = false;
    ASSERT_NO_THROW(Simulator(w, webot(), o));
    // The goal pose itself is free for the robot.
    World at_goal = w;
    at_goal.start = w.goal;
    at_goal.movers.clear();
    EXPECT_NO_THROW(Simulator(at_goal, webot(), o)) << "robot at the goal collides";
  }
}

TEST(Worlds, PaperExperimentsAsDescribed) {
  for (const char* name : {"open_space", "doorway", "block"}) {
    SCOPED_TRACE(name);
    const World w = loadWorld(worldPath(name));
    EXPECT_NEAR(std::hypot(w.goal.x_m - w.start.x_m, w.goal.y_m - w.start.y_m), 2.0, 1e-9);
    ASSERT_EQ(w.floor_marks.size(), 1u);
    EXPECT_EQ(w.floor_marks[0].size_m, Eigen::Vector2d(1.0, 0.6));
    EXPECT_TRUE(w.floor_marks[0].center_m.isApprox(Eigen::Vector2d(w.goal.x_m, w.goal.y_m)));
  }
  EXPECT_TRUE(loadWorld(worldPath("open_space")).obstacles.empty());
  // Doorway: the gap between the two walls' faces is about 0.8 m, on the straight line.
  const World d = loadWorld(worldPath("doorway"));
  ASSERT_EQ(d.obstacles.size(), 2u);
  const double gap = std::abs(d.obstacles[1].from_m.y() - d.obstacles[0].to_m.y());
  EXPECT_NEAR(gap, 0.8, 0.05);
  // Block: 1 x 1 m, standing in the swept path of a straight drive (by at least 10 cm) but
  // beside the line itself (so that the goal is clickable), tall enough for the lidar.
  const World b = loadWorld(worldPath("block"));
  ASSERT_EQ(b.obstacles.size(), 1u);
  EXPECT_EQ(b.obstacles[0].size_m, Eigen::Vector2d(1.0, 1.0));
  double half_width = 0.0;
  for (const auto& p : webot().footprint_m) {
    half_width = std::max(half_width, std::abs(p.y()));
  }
  const double edge = std::abs(b.obstacles[0].center_m.y()) - 0.5;
  EXPECT_GT(edge, 0.0);
  EXPECT_LT(edge, half_width - 0.1);
  EXPECT_GT(b.obstacles[0].center_m.x() - 0.5, 0.0);
  EXPECT_LT(b.obstacles[0].center_m.x() + 0.5, b.goal.x_m);
  EXPECT_GT(b.obstacles[0].height_m, webot().lidar.z_m);
  // Office: cluttered, a person, a goal 4-5 m away.
  const World o = loadWorld(worldPath("office"));
  EXPECT_GE(o.obstacles.size(), 6u);
  EXPECT_GE(o.movers.size(), 1u);
  const double reach = std::hypot(o.goal.x_m, o.goal.y_m);
  EXPECT_GE(reach, 4.0);
  EXPECT_LE(reach, 5.0);
}

TEST(Worlds, TestWorldsCoverTheUnseenCases) {
  const World n = loadWorld(worldPath("test/narrow_door"));
  EXPECT_NEAR(std::abs(n.obstacles[1].from_m.y() - n.obstacles[0].to_m.y()), 0.7, 1e-9);
  EXPECT_FALSE(loadWorld(worldPath("test/person_crossing")).movers.empty());
  const World f = loadWorld(worldPath("test/far_goal"));
  EXPECT_NEAR(std::hypot(f.goal.x_m, f.goal.y_m), 5.0, 1e-9);
  // wall_click: the lidar sees the wall before the goal point.
  const World wc = loadWorld(worldPath("test/wall_click"));
  Simulator sim(wc, webot(), {});
  const auto scan = sim.takeScan();
  ASSERT_TRUE(scan);
  EXPECT_LT(beamAt(*scan, 0.0), wc.goal.x_m - webot().lidar.x_m);
}

TEST(Worlds, TheGoalMarkIsVisibleFromTheStart) {
  for (const std::string& f : allWorldFiles()) {
    const World w = loadWorld(f);
    if (w.floor_marks.empty()) {
      continue;  // wall_click has no mark: its goal is hidden on purpose
    }
    for (std::uint64_t seed : {0u, 1u, 2u, 3u, 4u}) {
      SimOptions o;
      o.noise = seed == 0 ? NoiseKind::ideal : NoiseKind::realistic;
      o.seed = seed;
      Simulator sim(w, webot(), o);
      const auto frame = sim.takeFrame();
      ASSERT_TRUE(frame);
      EXPECT_TRUE(goalMarkVisible(sim, frame->bgr)) << f << " seed " << seed;
    }
  }
}

/// core's on_obstacle check on the first scan: every goal can be clicked from the start,
/// except in wall_click, where the click must be refused.
TEST(Worlds, TheGoalIsClickableFromTheStartExceptBehindTheWall) {
  const core::RobotConfig robot = webot();
  for (const std::string& f : allWorldFiles()) {
    const World w = loadWorld(f);
    for (std::uint64_t seed : {0u, 1u, 2u}) {
      SimOptions o;
      o.noise = seed == 0 ? NoiseKind::ideal : NoiseKind::realistic;
      o.seed = seed;
      o.render_camera = false;
      Simulator sim(w, robot, o);
      const auto scan = sim.takeScan();
      ASSERT_TRUE(scan);
      std::vector<double> angles, ranges;
      for (std::size_t i = 0; i < scan->ranges_m.size(); ++i) {
        angles.push_back(scan->angle_rad(i));
        ranges.push_back(scan->ranges_m[i]);
      }
      const core::LidarView view =
          core::makeLidarView(angles, ranges, scan->range_max_m, scan->sensor_pose);
      const core::Pose2D goal = core::compose(core::inverse(w.start), w.goal);
      const core::Refusal r =
          core::checkFloorPoint({goal.x_m, goal.y_m}, view, robot.footprint_m, goal.yaw_rad);
      const bool behind_wall = w.name == "wall_click";
      EXPECT_EQ(r, behind_wall ? core::Refusal::on_obstacle : core::Refusal::none)
          << f << " seed " << seed << ": " << core::refusalCode(r);
    }
  }
}

TEST(Worlds, TheWallHidesTheGoalInWallClick) {
  World w = loadWorld(worldPath("test/wall_click"));
  FloorMark m;  // paint the hidden goal to check that the wall covers it
  m.center_m = {w.goal.x_m, w.goal.y_m};
  w.floor_marks.push_back(m);
  Simulator sim(w, webot(), {});
  const auto px = sim.truePixelOf(m.center_m);
  ASSERT_TRUE(px) << "the goal's pixel must be inside the image";
  EXPECT_FALSE(goalMarkVisible(sim, sim.renderNow()));
}

}  // namespace
}  // namespace clickgo::sim::test
