/// @file test_world_load.cpp
/// @brief The world file: a valid file reads as written, defaults apply, and every broken
/// kind is refused with core::ConfigError naming the file and the key.

#include <gtest/gtest.h>

#include "sim_test_support.hpp"

namespace clickgo::sim::test {
namespace {

const char* kValid = R"(name: doorway
bounds_m: [-2.0, 6.0, -3.0, 3.0]
obstacles:
  - {type: box, center_m: [1.0, 1.8], size_m: [1.0, 0.5], yaw_deg: 30, height_m: 0.8}
  - {type: wall, from_m: [1.0, -3.0], to_m: [1.0, -0.45], thickness_m: 0.1, height_m: 2.0}
  - {type: cylinder, center_m: [2.0, 1.0], radius_m: 0.2, height_m: 1.0}
movers:
  - {radius_m: 0.25, height_m: 1.7, speed_mps: 0.8, path_m: [[3, -2], [3, 2]]}
floor_marks:
  - {center_m: [2.0, 0.0], size_m: [1.0, 0.6], yaw_deg: 0, color_rgb: [220, 30, 30]}
start: {x_m: 0.0, y_m: 0.5, yaw_deg: 90}
goal: {x_m: 2.0, y_m: 0.0, yaw_deg: 0}
timeout_s: 45
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) {
    text.replace(pos, from.size(), to);
  }
  return text;
}

TEST(WorldLoad, ValidFileReadsAsWritten) {
  const World w = loadWorld(writeTemp(kValid));
  EXPECT_EQ(w.name, "doorway");
  EXPECT_DOUBLE_EQ(w.bounds_m[0], -2.0);
  EXPECT_DOUBLE_EQ(w.bounds_m[3], 3.0);
  ASSERT_EQ(w.obstacles.size(), 3u);
  EXPECT_EQ(w.obstacles[0].type, Obstacle::Type::box);
  EXPECT_DOUBLE_EQ(w.obstacles[0].size_m.y(), 0.5);
  EXPECT_DOUBLE_EQ(w.obstacles[0].yaw_deg, 30.0);
  EXPECT_EQ(w.obstacles[1].type, Obstacle::Type::wall);
  EXPECT_DOUBLE_EQ(w.obstacles[1].to_m.y(), -0.45);
  EXPECT_EQ(w.obstacles[2].type, Obstacle::Type::cylinder);
  EXPECT_DOUBLE_EQ(w.obstacles[2].radius_m, 0.2);
  ASSERT_EQ(w.movers.size(), 1u);
  ASSERT_EQ(w.movers[0].path_m.size(), 2u);
  EXPECT_DOUBLE_EQ(w.movers[0].speed_mps, 0.8);
  ASSERT_EQ(w.floor_marks.size(), 1u);
  EXPECT_EQ(w.floor_marks[0].color_rgb[1], 30);
  EXPECT_DOUBLE_EQ(w.start.y_m, 0.5);
  EXPECT_NEAR(w.start.yaw_rad, core::kPi / 2, 1e-12);
  EXPECT_TRUE(w.has_goal);
  EXPECT_DOUBLE_EQ(w.goal.x_m, 2.0);
  EXPECT_DOUBLE_EQ(w.timeout_s, 45.0);
}

TEST(WorldLoad, OptionalKeysTakeTheirDefaults) {
  const World w = loadWorld(writeTemp(R"(bounds_m: [-1, 1, -1, 1]
floor_marks:
  - {center_m: [0.5, 0.0]}
movers:
  - {speed_mps: 0.5, path_m: [[0, 0.5], [0.5, 0.5]]}
obstacles:
  - {type: wall, from_m: [0.9, -1], to_m: [0.9, 1], height_m: 1}
start: {x_m: 0, y_m: 0}
)",
                                      "defaults"));
  EXPECT_EQ(w.name.rfind("defaults", 0), 0u);  // the file's stem
  EXPECT_FALSE(w.has_goal);
  EXPECT_DOUBLE_EQ(w.timeout_s, 60.0);
  EXPECT_DOUBLE_EQ(w.start.yaw_rad, 0.0);
  EXPECT_DOUBLE_EQ(w.floor_marks[0].size_m.x(), 1.0);
  EXPECT_DOUBLE_EQ(w.floor_marks[0].size_m.y(), 0.6);
  EXPECT_EQ(w.floor_marks[0].color_rgb[0], 220);
  EXPECT_DOUBLE_EQ(w.movers[0].radius_m, 0.25);
  EXPECT_DOUBLE_EQ(w.movers[0].height_m, 1.7);
  EXPECT_DOUBLE_EQ(w.obstacles[0].thickness_m, 0.1);
  // Absent lists are empty.
  const World bare = loadWorld(writeTemp("bounds_m: [-1, 1, -1, 1]\nstart: {x_m: 0, y_m: 0}\n"));
  EXPECT_TRUE(bare.obstacles.empty());
  EXPECT_TRUE(bare.movers.empty());
  EXPECT_TRUE(bare.floor_marks.empty());
}

struct Broken {
  const char* what;
  const char* from;
  const char* to;
  const char* key;
};
/// The ctest name says which break it is (not the struct's raw bytes).
void PrintTo(const Broken& b, std::ostream* os) {
  *os << b.key << ": " << b.what;
}

class WorldLoadBroken : public ::testing::TestWithParam<Broken> {};

TEST_P(WorldLoadBroken, IsRefusedNamingFileAndKey) {
  const Broken& b = GetParam();
  const std::string path = writeTemp(replaced(kValid, b.from, b.to));
  try {
    loadWorld(path);
    FAIL() << b.what << ": accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(e.file(), path) << b.what;
    EXPECT_EQ(e.key(), b.key) << b.what << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(b.key), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    EveryKind, WorldLoadBroken,
    ::testing::Values(
        Broken{"missing bounds", "bounds_m: [-2.0, 6.0, -3.0, 3.0]\n", "", "bounds_m"},
        Broken{"bounds x min >= max", "[-2.0, 6.0, -3.0, 3.0]", "[6.0, -2.0, -3.0, 3.0]",
               "bounds_m"},
        Broken{"bounds y min >= max", "[-2.0, 6.0, -3.0, 3.0]", "[-2.0, 6.0, 3.0, 3.0]",
               "bounds_m"},
        Broken{"bounds too short", "[-2.0, 6.0, -3.0, 3.0]", "[-2.0, 6.0, -3.0]", "bounds_m"},
        Broken{"bounds mistyped", "[-2.0, 6.0, -3.0, 3.0]", "[-2.0, six, -3.0, 3.0]",
               "bounds_m[1]"},
        Broken{"bounds not finite", "[-2.0, 6.0, -3.0, 3.0]", "[-2.0, .inf, -3.0, 3.0]",
               "bounds_m[1]"},
        Broken{"box size zero", "size_m: [1.0, 0.5]", "size_m: [0.0, 0.5]", "obstacles[0].size_m"},
        Broken{"box height negative", "yaw_deg: 30, height_m: 0.8", "yaw_deg: 30, height_m: -1",
               "obstacles[0].height_m"},
        Broken{"box height missing", ", yaw_deg: 30, height_m: 0.8}", ", yaw_deg: 30}",
               "obstacles[0].height_m"},
        Broken{"box yaw NaN", "yaw_deg: 30", "yaw_deg: .nan", "obstacles[0].yaw_deg"},
        Broken{"box centre mistyped", "center_m: [1.0, 1.8]", "center_m: here",
               "obstacles[0].center_m"},
        Broken{"unknown obstacle type", "type: cylinder", "type: cone", "obstacles[2].type"},
        Broken{"wall of zero length", "to_m: [1.0, -0.45]", "to_m: [1.0, -3.0]",
               "obstacles[1].to_m"},
        Broken{"wall thickness zero", "thickness_m: 0.1", "thickness_m: 0",
               "obstacles[1].thickness_m"},
        Broken{"cylinder radius missing", "radius_m: 0.2, ", "", "obstacles[2].radius_m"},
        Broken{"unknown obstacle key", "radius_m: 0.2,", "radius_m: 0.2, heigth_m: 3,",
               "obstacles[2].heigth_m"},
        Broken{"obstacles not a list",
               "obstacles:\n  - {type: box, center_m: [1.0, 1.8], size_m: [1.0, 0.5], yaw_deg: 30, "
               "height_m: 0.8}\n  - {type: wall, from_m: [1.0, -3.0], to_m: [1.0, -0.45], "
               "thickness_m: 0.1, height_m: 2.0}\n  - {type: cylinder, center_m: [2.0, 1.0], "
               "radius_m: 0.2, height_m: 1.0}\n",
               "obstacles: 3\n", "obstacles"},
        Broken{"obstacle not a map",
               "  - {type: box, center_m: [1.0, 1.8], size_m: [1.0, 0.5], yaw_deg: 30, "
               "height_m: 0.8}",
               "  - box", "obstacles[0]"},
        Broken{"mover path of one point", "path_m: [[3, -2], [3, 2]]", "path_m: [[3, -2]]",
               "movers[0].path_m"},
        Broken{"mover point mistyped", "path_m: [[3, -2], [3, 2]]", "path_m: [[3, -2], [3]]",
               "movers[0].path_m[1]"},
        Broken{"mover speed negative", "speed_mps: 0.8", "speed_mps: -0.1", "movers[0].speed_mps"},
        Broken{"mover speed missing", "speed_mps: 0.8, ", "", "movers[0].speed_mps"},
        Broken{"mover radius zero", "radius_m: 0.25", "radius_m: 0", "movers[0].radius_m"},
        Broken{"mark colour above 255", "[220, 30, 30]", "[220, 300, 30]",
               "floor_marks[0].color_rgb"},
        Broken{"mark colour negative", "[220, 30, 30]", "[220, 30, -1]",
               "floor_marks[0].color_rgb"},
        Broken{"mark colour not integer", "[220, 30, 30]", "[220, 30.5, 30]",
               "floor_marks[0].color_rgb"},
        Broken{"mark size negative", "size_m: [1.0, 0.6]", "size_m: [1.0, -0.6]",
               "floor_marks[0].size_m"},
        Broken{"start missing", "start: {x_m: 0.0, y_m: 0.5, yaw_deg: 90}\n", "", "start"},
        Broken{"start x missing", "start: {x_m: 0.0, ", "start: {", "start.x_m"},
        Broken{"start outside bounds", "start: {x_m: 0.0", "start: {x_m: 7.0", "start"},
        Broken{"start yaw mistyped", "yaw_deg: 90", "yaw_deg: north", "start.yaw_deg"},
        Broken{"goal outside bounds", "goal: {x_m: 2.0, y_m: 0.0", "goal: {x_m: 2.0, y_m: -9.0",
               "goal"},
        Broken{"timeout zero", "timeout_s: 45", "timeout_s: 0", "timeout_s"},
        Broken{"timeout mistyped", "timeout_s: 45", "timeout_s: [45]", "timeout_s"},
        Broken{"unknown top-level key", "timeout_s: 45", "timeout_s: 45\nspeed: 3", "speed"}));

TEST(WorldLoad, FileLevelErrorsNameTheFile) {
  const std::string missing = "/nonexistent/clickgo/world.yaml";
  EXPECT_THROW(
      {
        try {
          loadWorld(missing);
        } catch (const core::ConfigError& e) {
          EXPECT_EQ(e.file(), missing);
          throw;
        }
      },
      core::ConfigError);
  const std::string empty = writeTemp("");
  EXPECT_THROW(loadWorld(empty), core::ConfigError);
  const std::string syntax = writeTemp("bounds_m: [-1, 1, -1, 1\nstart: {x_m: 0}\n");
  try {
    loadWorld(syntax);
    FAIL() << "syntax error accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(e.file(), syntax);
    EXPECT_NE(std::string(e.what()).find("syntax"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("line 2, column"), std::string::npos) << e.what();
  }
  EXPECT_THROW(loadWorld(writeTemp("- just\n- a list\n")), core::ConfigError);
}

TEST(WorldLoad, StartInCollisionIsRefusedBySimulator) {
  World w = loadWorld(writeTemp(kValid));
  w.start = {1.0, 1.8, 0.0};  // inside the box
  try {
    Simulator sim(w, webot(), {});
    FAIL() << "start inside a box accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(e.key(), "start");
    EXPECT_EQ(e.file(), w.file);
  }
  w.start = {0.05, 0.0, 0.0};  // free floor
  EXPECT_NO_THROW(Simulator(w, webot(), {}));
  w.start = {-1.9, 0.0, 0.0};  // footprint crosses the bounds
  EXPECT_THROW(Simulator(w, webot(), {}), core::ConfigError);
}

}  // namespace
}  // namespace clickgo::sim::test
