/// @file test_suite.cpp
/// @brief clickgo-bench --suite: the generated worlds (deterministic, valid, the goal in view)
/// and a short run of each family with the real navigator (the report's fields, not success).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "clickgo/bench/suite.hpp"
#include "nav_fixture.hpp"

namespace clickgo::bench {
namespace {

constexpr std::uint64_t kSeeds[] = {1, 2, 7};

TEST(SuiteWorlds, TheSameSeedGivesTheSameWorldsAndOtherSeedsOthers) {
  const core::RobotConfig robot = nav::test::webot();
  for (const std::string& family : suiteFamilies()) {
    for (int i = 0; i < 3; ++i) {
      const GeneratedWorld a = generateWorld(family, 5, i, robot);
      const GeneratedWorld b = generateWorld(family, 5, i, robot);
      EXPECT_EQ(a.yaml, b.yaml) << family << " " << i;
      EXPECT_EQ(a.params, b.params) << family << " " << i;
      EXPECT_NE(a.yaml, generateWorld(family, 6, i, robot).yaml) << family << " " << i;
      EXPECT_NE(a.yaml, generateWorld(family, 5, i + 3, robot).yaml) << family << " " << i;
    }
  }
  EXPECT_THROW(generateWorld("corridors", 1, 0, robot), std::invalid_argument);
  EXPECT_THROW(generateWorld("doors", 1, -1, robot), std::invalid_argument);
}

/// The goal pixel shows the same colour with and without the obstacles and people: nothing
/// stands between the camera and the goal (checked by rendering, not by the generator's rays).
void expectGoalInView(const sim::World& w, const core::RobotConfig& robot) {
  sim::SimOptions so;
  so.render_camera = false;
  const sim::Simulator sim(w, robot, so);
  const auto px = sim.truePixelOf({w.goal.x_m, w.goal.y_m});
  ASSERT_TRUE(px) << w.name;
  EXPECT_GE(px->u, 0.0);
  EXPECT_LE(px->u, robot.camera.width_px - 1.0);
  sim::World bare = w;
  bare.obstacles.clear();
  bare.movers.clear();
  const sim::Simulator empty(bare, robot, so);
  const cv::Mat with = sim.renderNow(), without = empty.renderNow();
  const cv::Point p(static_cast<int>(std::lround(px->u)), static_cast<int>(std::lround(px->v)));
  EXPECT_EQ(with.at<cv::Vec3b>(p), without.at<cv::Vec3b>(p)) << w.name << ": the goal is hidden";
}

TEST(SuiteWorlds, EveryWorldValidatesReadsBackFromItsFileAndShowsItsGoal) {
  const core::RobotConfig robot = nav::test::webot();
  const auto dir =
      std::filesystem::temp_directory_path() / ("clickgo_suite_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (const std::string& family : suiteFamilies()) {
    for (const std::uint64_t seed : kSeeds) {
      for (int i = 0; i < 4; ++i) {
        const GeneratedWorld g = generateWorld(family, seed, i, robot);
        SCOPED_TRACE(g.world.name);
        EXPECT_EQ(checkGeneratedWorld(g.world, robot), "");
        EXPECT_TRUE(g.world.has_goal);
        // The file replays the same world.
        const auto path = dir / generatedWorldFileName(family, seed, i);
        std::ofstream(path) << g.yaml;
        const sim::World back = sim::loadWorld(path.string());
        EXPECT_EQ(sim::worldToYaml(back), sim::worldToYaml(g.world));
        expectGoalInView(g.world, robot);
        // The drawn parameters stay in the ranges.
        const auto& p = g.params;
        if (family == "doors") {
          EXPECT_GE(p["door_width_m"].get<double>(), 0.65);
          EXPECT_LE(p["door_width_m"].get<double>(), 1.0);
          EXPECT_LE(std::abs(p["door_offset_m"].get<double>()), 0.6);
          EXPECT_LE(std::abs(p["wall_angle_deg"].get<double>()), 45.0);
          EXPECT_GE(g.world.obstacles.size(), 1u);
        } else if (family == "people") {
          EXPECT_GE(p["speed_mps"].get<double>(), 0.4);
          EXPECT_LE(p["speed_mps"].get<double>(), 1.2);
          ASSERT_GE(g.world.movers.size(), 1u);
          for (const auto& m : g.world.movers)
            EXPECT_EQ(m.yields, p["yields"].get<bool>());
        } else {
          EXPECT_GE(g.world.obstacles.size(), 1u);
        }
      }
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(SuiteWorlds, APersonWalkingIntoTheStandingRobotFailsTheTrialAsWalkedInto) {
  // The goal is behind the robot (not in view): the robot never moves; a person who does not
  // yield walks into it during the settle time.
  sim::World w;
  w.name = "walked_into";
  w.bounds_m = {-3, 3, -3, 3};
  w.goal = {-2.0, 0.0, 0.0};
  w.has_goal = true;
  sim::Mover m;
  m.speed_mps = 1.2;
  m.path_m = {{0.0, 0.8}, {0.0, -2.5}};
  w.movers.push_back(m);
  RunOptions o;
  const TrialResult r = runTrial(w, nav::test::webot(), o, 0);
  EXPECT_TRUE(r.collided);
  EXPECT_TRUE(r.contact_robot_still);
  EXPECT_FALSE(r.contact_robot_moving);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.reason.find("walked into the robot at rest"), std::string::npos) << r.reason;
  const auto j = trialJson(r);
  EXPECT_TRUE(j["contact_robot_still"].get<bool>());
  EXPECT_EQ(j["contacts"][0]["kind"], "robot_still");
}

class SuiteRun : public ::testing::TestWithParam<std::string> {};

TEST_P(SuiteRun, TwoTrialsReportEveryField) {
  const std::string family = GetParam();
  const core::RobotConfig robot = nav::test::webot();
  RunOptions o;
  o.noise = sim::NoiseKind::realistic;
  o.seed = 3;
  const FamilyRun run = runFamily(family, robot, o, 2, -1, "");
  ASSERT_EQ(run.trials.size(), 2u);
  const FamilySummary s = summarizeFamily(run);
  const nlohmann::json j = familyJson(run, s, o, "webot.yaml");
  EXPECT_EQ(j["suite"], family);
  ASSERT_EQ(j["trials"].size(), 2u);
  int moving = 0, still = 0;
  for (const auto& t : j["trials"]) {
    for (const char* key :
         {"dx_m", "dy_m", "dyaw_rad", "time_s", "t_min_s", "path_m", "collided",
          "contact_robot_moving", "contact_robot_still", "contacts", "success", "reason",
          "final_state", "index", "world_file", "world_params", "rerun"})
      EXPECT_TRUE(t.contains(key)) << key;
    const bool m = t["contact_robot_moving"], st = t["contact_robot_still"];
    EXPECT_EQ(t["collided"].get<bool>(), m || st);
    if (m || st) {
      EXPECT_FALSE(t["success"].get<bool>());
      EXPECT_EQ(t["reason"].get<std::string>().rfind("contact: ", 0), 0u) << t["reason"];
    }
    EXPECT_GT(t["t_min_s"].get<double>(), 0.0);
    EXPECT_FALSE(t["world_params"].empty());
    EXPECT_NE(t["rerun"].get<std::string>().find("--suite " + family + " --seed 3"),
              std::string::npos);
    moving += m;
    still += st;
  }
  EXPECT_EQ(j["summary"]["contacts_robot_moving"], moving);
  EXPECT_EQ(j["summary"]["contacts_robot_still"], still);
  EXPECT_EQ(j["summary"]["trials"], 2);
  const std::string table = familyTable(run, s, o);
  EXPECT_NE(table.find("suite " + family + ": 2 trials"), std::string::npos) << table;
  EXPECT_NE(table.find("moved into"), std::string::npos);
  EXPECT_NE(table.find("walked into"), std::string::npos);
  // --only-trial reproduces trial 1 exactly (same world, same noise).
  const FamilyRun again = runFamily(family, robot, o, 2, 1, "");
  ASSERT_EQ(again.trials.size(), 1u);
  EXPECT_EQ(again.worlds[0].yaml, run.worlds[1].yaml);
  EXPECT_EQ(again.trials[0].dx_m, run.trials[1].dx_m);
  EXPECT_EQ(again.trials[0].reason, run.trials[1].reason);
}

INSTANTIATE_TEST_SUITE_P(Families, SuiteRun, ::testing::Values("doors", "people", "clutter"));

}  // namespace
}  // namespace clickgo::bench
