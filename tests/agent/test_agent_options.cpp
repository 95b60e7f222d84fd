// clickgo-agent command line (docs/CONTRACT.md §Agent command line).
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include "clickgo/core/version.hpp"
#include "clickgo/service/agent_options.hpp"

namespace clickgo::service {
namespace {

ParsedArgs parse(std::vector<const char*> args) {
  args.insert(args.begin(), "clickgo-agent");
  return parseAgentArgs(static_cast<int>(args.size()), args.data());
}

TEST(AgentOptions, DefaultsAndAllFlags) {
  auto a = parse({"--robot", "webot", "--world", "open_space"});
  ASSERT_TRUE(a.options) << a.message;
  EXPECT_EQ(a.options->domain_id, 0);
  EXPECT_DOUBLE_EQ(a.options->realtime_factor, 1.0);
  EXPECT_FALSE(a.options->log_json);
  EXPECT_EQ(a.options->sim_noise, "ideal");
  EXPECT_EQ(a.options->sim_seed, 1u);
  EXPECT_EQ(a.options->video_encoding, "jpeg");
  EXPECT_EQ(a.options->video_kbps, 1000);
  EXPECT_TRUE(a.options->robot_id.empty());  // the robot's name is used
  EXPECT_NE(a.options->robot_file.find("robots/webot.yaml"), std::string::npos);
  EXPECT_NE(a.options->world_file.find("worlds/open_space.yaml"), std::string::npos);

  a = parse(
      {"--robot",  "r.yaml",       "--world",    "w.yaml",     "--robot-id", "bot7",
       "--domain", "232",          "--security", "/etc/sec",   "--log-json", "--realtime-factor",
       "2.5",      "--sim-noise",  "realistic",  "--sim-seed", "42",         "--video",
       "h264",     "--video-kbps", "600"});
  ASSERT_TRUE(a.options) << a.message;
  EXPECT_EQ(a.options->robot_id, "bot7");
  EXPECT_EQ(a.options->domain_id, 232);
  EXPECT_EQ(a.options->security_dir, "/etc/sec");
  EXPECT_TRUE(a.options->log_json);
  EXPECT_DOUBLE_EQ(a.options->realtime_factor, 2.5);
  EXPECT_EQ(a.options->sim_noise, "realistic");
  EXPECT_EQ(a.options->sim_seed, 42u);
  EXPECT_EQ(a.options->video_encoding, "h264");
  EXPECT_EQ(a.options->video_kbps, 600);
  EXPECT_EQ(a.options->robot_file, "r.yaml");
}

TEST(AgentOptions, HardwareTakesAFileOrAPreset) {
  const auto a = parse({"--robot", "webot", "--hardware", "base.yaml"});
  ASSERT_TRUE(a.options) << a.message;
  EXPECT_EQ(a.options->hardware_file, "base.yaml");
  EXPECT_TRUE(a.options->world_file.empty());
  const auto p = parse({"--robot", "webot", "--hardware", "turtlebot4"});
  ASSERT_TRUE(p.options) << p.message;
  EXPECT_NE(p.options->hardware_file.find("hardware/turtlebot4.yaml"), std::string::npos)
      << p.options->hardware_file;
}

TEST(AgentOptions, BadUsageExits2) {
  for (const auto& args : std::vector<std::vector<const char*>>{
           {"--world", "w.yaml"},                                    // no robot
           {"--robot", "webot"},                                     // no world
           {"--robot", "webot", "--world", "w", "--hardware", "h"},  // both
           {"--robot", "webot", "--world", "w", "--domain", "233"},  // above 232
           {"--robot", "webot", "--world", "w", "--domain", "-1"},
           {"--robot", "webot", "--world", "w", "--realtime-factor", "0"},
           {"--robot", "webot", "--world", "w", "--realtime-factor", "nan"},
           {"--robot", "webot", "--world", "w", "--sim-noise", "noisy"},  // not a profile
           {"--robot", "webot", "--world", "w", "--sim-seed", "-3"},
           {"--robot", "webot", "--world", "w", "--video", "vp8"},  // not a codec
           {"--robot", "webot", "--world", "w", "--video-kbps", "50"},
           {"--robot", "webot", "--world", "w", "--video-kbps", "1e9"},
           {"--robot", "webot", "--world", "w", "--bogus"}}) {
    const auto a = parse(args);
    EXPECT_FALSE(a.options) << args.back();
    EXPECT_EQ(a.exit_code, 2) << args.back();
    EXPECT_FALSE(a.message.empty());
  }
}

TEST(AgentOptions, APresetNameWinsOverAFileOfThatNameInTheWorkingDirectory) {
  // Files named like presets, in the working directory: a bare name is still the preset (a
  // file left there must not change the robot), a path names the file.
  char tmpl[] = "/tmp/clickgo_preset_XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const std::string dir = tmpl;
  std::ofstream(dir + "/webot") << "robot: {name: impostor}\n";
  std::ofstream(dir + "/open_space") << "bounds_m: [0, 1, 0, 1]\n";
  const std::filesystem::path cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  const auto preset = parse({"--robot", "webot", "--world", "open_space"});
  const auto local = parse({"--robot", "./webot", "--world", "./open_space"});
  const auto absent = parse({"--robot", "nosuchpreset", "--world", "open_space"});
  std::filesystem::current_path(cwd);
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(preset.options) << preset.message;
  EXPECT_NE(preset.options->robot_file.find("robots/webot.yaml"), std::string::npos)
      << preset.options->robot_file;
  EXPECT_NE(preset.options->world_file.find("worlds/open_space.yaml"), std::string::npos)
      << preset.options->world_file;
  ASSERT_TRUE(local.options) << local.message;
  EXPECT_EQ(local.options->robot_file, "./webot");
  EXPECT_EQ(local.options->world_file, "./open_space");
  ASSERT_TRUE(absent.options) << absent.message;
  EXPECT_EQ(absent.options->robot_file, "nosuchpreset");  // the loader names it, exit 2
}

TEST(AgentOptions, VersionExits0WithTheVersion) {
  const auto a = parse({"--version"});
  EXPECT_FALSE(a.options);
  EXPECT_EQ(a.exit_code, 0);
  EXPECT_EQ(a.message.rfind("clickgo-agent ", 0), 0u) << a.message;
  EXPECT_NE(a.message.find(clickgo::core::versionString()), std::string::npos) << a.message;
}

TEST(AgentOptions, LinkTakesAProfileFile) {
  auto a = parse({"--robot", "webot", "--world", "open_space"});
  ASSERT_TRUE(a.options) << a.message;
  EXPECT_TRUE(a.options->link_file.empty());  // the LAN link
  a = parse({"--robot", "webot", "--world", "open_space", "--link", "links/wan.yaml"});
  ASSERT_TRUE(a.options) << a.message;
  EXPECT_EQ(a.options->link_file, "links/wan.yaml");  // read (and refused) when the node is made
}

TEST(AgentOptions, HelpExits0) {
  const auto a = parse({"--help"});
  EXPECT_FALSE(a.options);
  EXPECT_EQ(a.exit_code, 0);
  EXPECT_NE(a.message.find("--realtime-factor"), std::string::npos);
}

}  // namespace
}  // namespace clickgo::service
