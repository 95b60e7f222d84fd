// clickgo-project, run as a process: JSON outputs, exit codes 0 / 3 / 2, --batch.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>

#include "clickgo/core/projection.hpp"
#include "clickgo/core/robot_config.hpp"
#include "test_support.hpp"

namespace clickgo::test {
namespace {

struct ProcessResult {
  int code = -1;
  std::string out;
  std::string err;
};

class ProjectCli : public ::testing::Test {
 protected:
  ProcessResult run(const std::string& args, const std::string& input = "") {
    const std::string in = dir_.write("stdin.txt", input);
    const std::string out = dir_.path() + "/stdout.txt";
    const std::string err = dir_.path() + "/stderr.txt";
    const std::string cmd = std::string("'") + CLICKGO_PROJECT_BIN + "' " + args + " <'" + in +
                            "' >'" + out + "' 2>'" + err + "'";
    const int status = std::system(cmd.c_str());
    ProcessResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = readFile(out);
    r.err = readFile(err);
    return r;
  }
  std::string robot() const { return "--robot '" + robotFile("webot.yaml") + "'"; }

  TempDir dir_;
  core::RobotConfig cfg_ = core::loadRobotConfig(robotFile("webot.yaml"));
  core::Projector pr_{core::CameraModel(cfg_.camera), cfg_.rig().baseToOptical(cfg_.joints_deg),
                      cfg_.max_range_m};
};

TEST_F(ProjectCli, PixelOnTheFloor) {
  const ProcessResult r = run(robot() + " --pixel 320 400");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("ok"), true);
  const core::FloorHit expected = pr_.pixelToFloor({320, 400});
  EXPECT_NEAR(j.at("x").get<double>(), expected.point_m.x(), 1e-9);
  EXPECT_NEAR(j.at("y").get<double>(), expected.point_m.y(), 1e-9);
  EXPECT_EQ(j.size(), 3u);
}

TEST_F(ProjectCli, PixelRefusalsExitThree) {
  const std::vector<std::pair<std::string, std::string>> cases{{"--pixel 320 5", "above_horizon"},
                                                               {"--pixel 640 400", "outside_image"},
                                                               {"--pixel -1 400", "outside_image"},
                                                               {"--pixel 320 120", "beyond_range"}};
  for (const auto& [args, code] : cases) {
    const ProcessResult r = run(robot() + " " + args);
    EXPECT_EQ(r.code, 3) << args << " " << r.out << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("ok"), false);
    EXPECT_EQ(j.at("error"), code) << args;
    EXPECT_FALSE(j.at("message").get<std::string>().empty());
  }
  const auto far = nlohmann::json::parse(run(robot() + " --pixel 320 120").out);
  EXPECT_NE(far.at("message").get<std::string>().find("6.0 m"), std::string::npos);
}

TEST_F(ProjectCli, GroundToPixelAndRefusals) {
  ProcessResult r = run(robot() + " --ground 2.0 0.3");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  const core::PixelHit expected = pr_.floorToPixel({2.0, 0.3});
  EXPECT_NEAR(j.at("u").get<double>(), expected.pixel.u, 1e-9);
  EXPECT_NEAR(j.at("v").get<double>(), expected.pixel.v, 1e-9);
  r = run(robot() + " --ground -2 0");
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(nlohmann::json::parse(r.out).at("error"), "behind_camera");
  r = run(robot() + " --ground 2 -5");
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(nlohmann::json::parse(r.out).at("error"), "outside_image");
}

TEST_F(ProjectCli, JointsChangeTheProjection) {
  const ProcessResult r = run(robot() + " --joint tilt=35 --joint pan=10 --pixel 320 300");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const core::Projector moved(core::CameraModel(cfg_.camera),
                              cfg_.rig().baseToOptical({{"tilt", 35.0}, {"pan", 10.0}}), 6.0);
  const core::FloorHit expected = moved.pixelToFloor({320, 300});
  ASSERT_TRUE(expected.ok());
  EXPECT_NEAR(j.at("x").get<double>(), expected.point_m.x(), 1e-9);
  EXPECT_NEAR(j.at("y").get<double>(), expected.point_m.y(), 1e-9);
  EXPECT_GT(expected.point_m.y(), 0.05);  // pan left
}

TEST_F(ProjectCli, BadUsageExitsTwo) {
  for (const std::string& args :
       {robot() + " --joint zoom=3 --pixel 1 2", robot() + " --joint tilt=abc --pixel 1 2",
        robot() + " --joint tilt --pixel 1 2", robot() + " --pixel 320", robot() + " --pixel a b",
        robot(), robot() + " --pixel 1 2 --ground 1 2", std::string("--pixel 1 2"),
        std::string("--robot /nonexistent.yaml --pixel 1 2"), robot() + " --no-such-flag"}) {
    const ProcessResult r = run(args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_FALSE(r.err.empty()) << args;
    EXPECT_TRUE(r.out.empty()) << args;
  }
  EXPECT_NE(run(robot() + " --joint zoom=3 --pixel 1 2").err.find("zoom"), std::string::npos);
}

TEST_F(ProjectCli, BrokenRobotFileExitsTwoNamingTheKey) {
  std::string text = readFile(robotFile("webot.yaml"));
  text.replace(text.find("max_speed_mps: 0.4"), 18, "max_speed_mps: -1");
  const std::string broken = dir_.write("broken.yaml", text);
  dir_.write("webot_camera.yaml", readFile(robotFile("webot_camera.yaml")));
  const ProcessResult r = run("--robot '" + broken + "' --pixel 320 400");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("robot.max_speed_mps"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(broken), std::string::npos) << r.err;
}

TEST_F(ProjectCli, BatchWritesOneLinePerInputLine) {
  const std::string input =
      "320 400\n"
      "320 5\n"          // above the horizon
      "not a pixel\n"    // malformed
      "\t100\t300 \r\n"  // tabs, CR
      "1 2 3\n"          // malformed
      "\n"               // malformed (empty)
      "600 470";         // no final newline
  const ProcessResult r = run(robot() + " --batch", input);
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream out(r.out);
  std::vector<std::string> lines;
  for (std::string line; std::getline(out, line);) {
    lines.push_back(line);
  }
  ASSERT_EQ(lines.size(), 7u) << r.out;
  auto expect_point = [&](const std::string& line, double u, double v) {
    const core::FloorHit hit = pr_.pixelToFloor({u, v});
    ASSERT_TRUE(hit.ok());
    double x = 0;
    double y = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf %lf", &x, &y), 2) << line;
    EXPECT_NEAR(x, hit.point_m.x(), 1e-6);
    EXPECT_NEAR(y, hit.point_m.y(), 1e-6);
  };
  expect_point(lines[0], 320, 400);
  EXPECT_EQ(lines[1], "nan nan");
  EXPECT_EQ(lines[2], "nan nan");
  expect_point(lines[3], 100, 300);
  EXPECT_EQ(lines[4], "nan nan");
  EXPECT_EQ(lines[5], "nan nan");
  expect_point(lines[6], 600, 470);
  EXPECT_NE(r.err.find("line 3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 6"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("line 2:"), std::string::npos) << r.err;  // a refusal is not malformed
}

TEST_F(ProjectCli, BatchOfManyLinesKeepsOrderAcrossBufferBoundaries) {
  std::string input;
  std::vector<core::Pixel> pixels;
  for (int i = 0; i < 200000; ++i) {
    const core::Pixel p{(i * 37) % 640 + 0.25, 250 + (i * 13) % 230 + 0.5};
    pixels.push_back(p);
    input += std::to_string(p.u) + " " + std::to_string(p.v) + "\n";
  }
  const ProcessResult r = run(robot() + " --batch", input);
  ASSERT_EQ(r.code, 0);
  EXPECT_TRUE(r.err.empty()) << r.err.substr(0, 500);
  std::istringstream out(r.out);
  size_t i = 0;
  for (std::string line; std::getline(out, line); ++i) {
    ASSERT_LT(i, pixels.size());
    const core::FloorHit hit = pr_.pixelToFloor(pixels[i]);
    if (!hit.ok()) {
      EXPECT_EQ(line, "nan nan");
      continue;
    }
    double x = 0;
    double y = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf %lf", &x, &y), 2);
    ASSERT_NEAR(x, hit.point_m.x(), 1e-6) << i;
    ASSERT_NEAR(y, hit.point_m.y(), 1e-6) << i;
  }
  EXPECT_EQ(i, pixels.size());
}

TEST_F(ProjectCli, HelpExitsZero) {
  const ProcessResult r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--batch"), std::string::npos);
}

}  // namespace
}  // namespace clickgo::test
