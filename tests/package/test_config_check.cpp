// clickgo::service::checkConfiguration (clickgo-agent --check) on the presets and on broken
// copies of them: every file reported, and the first bad one named with its key.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "clickgo/core/resources.hpp"
#include "clickgo/service/config_check.hpp"
#include "temp_dir.hpp"

namespace clickgo::service {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

AgentOptions simulatorOptions() {
  AgentOptions o;
  o.robot_file = core::resourcePath("robots/webot.yaml");
  o.world_file = core::resourcePath("worlds/doorway.yaml");
  return o;
}

TEST(ConfigCheck, ThePresetsPassAndEveryFileIsReported) {
  AgentOptions o = simulatorOptions();
  o.link_file = core::resourcePath("links/wan-robot-listens.yaml");
  const CheckReport r = checkConfiguration(o);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.files.size(), 5u);
  EXPECT_EQ(r.files[0].kind, "robot");
  EXPECT_EQ(r.files[1].kind, "camera");
  EXPECT_EQ(r.files[2].kind, "world");
  EXPECT_EQ(r.files[3].kind, "navigator");
  EXPECT_EQ(r.files[3].path, core::resourcePath("nav/reactive.ini"));
  EXPECT_EQ(r.files[4].kind, "link");
  EXPECT_NE(r.files[4].summary.find("tcp"), std::string::npos) << r.files[4].summary;
  std::ostringstream out, err;
  EXPECT_EQ(printCheckReport(r, out, err), 0);
  EXPECT_NE(out.str().find("ok (5 files)"), std::string::npos) << out.str();
  EXPECT_TRUE(err.str().empty());
}

TEST(ConfigCheck, AHardwareFileIsReadInsteadOfAWorld) {
  AgentOptions o = simulatorOptions();
  o.world_file.clear();
  o.hardware_file = core::resourcePath("hardware/turtlebot4.yaml");
  const CheckReport r = checkConfiguration(o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.files[2].kind, "hardware");
  EXPECT_NE(r.files[2].summary.find("ros2"), std::string::npos) << r.files[2].summary;
}

TEST(ConfigCheck, TheFirstBadFileIsNamedWithItsKeyAndTheExitIs2) {
  const test_support::TempDir dir("clickgo_check");
  // A navigator configuration without its PTG count.
  std::string ini = readFile(core::resourcePath("nav/reactive.ini"));
  ini = std::regex_replace(ini, std::regex("PTG_COUNT\\s*=[^\\n]*"), "");
  AgentOptions o = simulatorOptions();
  o.navigator_ini = dir.write("reactive.ini", ini);
  CheckReport r = checkConfiguration(o);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error_file, o.navigator_ini);
  EXPECT_NE(r.error.find("PTG_COUNT"), std::string::npos) << r.error;
  EXPECT_EQ(r.files.size(), 3u) << "robot, camera and world were read before";
  std::ostringstream out, err;
  EXPECT_EQ(printCheckReport(r, out, err), 2);
  EXPECT_NE(err.str().find(o.navigator_ini), std::string::npos) << err.str();

  // A link profile with a bad transport.
  o = simulatorOptions();
  o.link_file = dir.write("link.yaml", "link:\n  transport: carrier-pigeon\n");
  r = checkConfiguration(o);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error_file, o.link_file);
  EXPECT_NE(r.error_key.find("transport"), std::string::npos) << r.error;

  // A robot file that does not exist.
  o = simulatorOptions();
  o.robot_file = dir.file("none.yaml");
  r = checkConfiguration(o);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error_file, o.robot_file);
  EXPECT_TRUE(r.files.empty());
}

}  // namespace
}  // namespace clickgo::service
