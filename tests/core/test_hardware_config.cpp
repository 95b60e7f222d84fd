// The hardware file: the presets read, and every kind of broken file is refused naming the
// file and the dotted key.
#include <gtest/gtest.h>

#include "clickgo/core/hardware_config.hpp"
#include "clickgo/core/robot_config.hpp"
#include "test_support.hpp"

namespace clickgo::test {
namespace {

using core::ConfigError;

const char* const kGood = R"(base: {type: ros2, cmd_vel: cmd_vel, odom: odom}
lidar: {type: rplidar, port: /dev/ttyUSB0, baud: 256000}
camera: {type: opencv, source: /dev/video0, width: 640, height: 480, fps: 30}
joints: {type: fixed}
ros2: {domain: 7, namespace: robot1}
)";

TEST(HardwareConfig, AGoodFileReads) {
  TempDir dir;
  const auto h = core::loadHardwareConfig(dir.write("hw.yaml", kGood));
  EXPECT_EQ(h.base.type, "ros2");
  EXPECT_EQ(h.base.odom, "odom");
  EXPECT_EQ(h.lidar.type, "rplidar");
  EXPECT_EQ(h.lidar.port, "/dev/ttyUSB0");
  EXPECT_EQ(h.lidar.baud, 256000);
  EXPECT_EQ(h.camera.type, "opencv");
  EXPECT_EQ(h.camera.width_px, 640);
  EXPECT_DOUBLE_EQ(h.camera.fps, 30.0);
  EXPECT_EQ(h.joints.type, "fixed");
  EXPECT_EQ(h.ros2.domain, 7);
  EXPECT_EQ(h.ros2.namespace_, "robot1");
  EXPECT_TRUE(h.usesRos2());
}

TEST(HardwareConfig, ThePresetsRead) {
  for (const char* name : {"turtlebot4", "ros2_base_rplidar_usbcam", "sim_ros2"}) {
    const std::string path = std::string(CLICKGO_ROBOTS_DIR) + "/../hardware/" + name + ".yaml";
    EXPECT_NO_THROW((void)core::loadHardwareConfig(path)) << path;
  }
  const auto h = core::loadHardwareConfig(std::string(CLICKGO_ROBOTS_DIR) +
                                          "/../hardware/sim_ros2.yaml");
  EXPECT_EQ(h.camera.topic, "image_raw/compressed");
  EXPECT_EQ(h.lidar.topic, "scan");
}

struct Broken {
  std::string name, from, to, key, fragment;
};

class BrokenHardware : public ::testing::TestWithParam<Broken> {};

TEST_P(BrokenHardware, IsRefusedNamingFileAndKey) {
  const Broken& c = GetParam();
  TempDir dir;
  std::string text = kGood;
  const auto at = text.find(c.from);
  ASSERT_NE(at, std::string::npos) << c.from;
  text.replace(at, c.from.size(), c.to);
  const std::string path = dir.write("hw.yaml", text);
  try {
    (void)core::loadHardwareConfig(path);
    FAIL() << c.name << ": accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), path) << what;
    EXPECT_EQ(e.key(), c.key) << what;
    EXPECT_NE(what.find(c.fragment), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BrokenHardware,
    ::testing::Values(
        Broken{"no_base", "base: {type: ros2, cmd_vel: cmd_vel, odom: odom}\n", "", "base",
               "missing"},
        Broken{"base_type", "base: {type: ros2", "base: {type: serial", "base.type",
               "must be ros2"},
        Broken{"lidar_type", "type: rplidar", "type: hokuyo", "lidar.type", "rplidar or ros2"},
        Broken{"no_port", "port: /dev/ttyUSB0, ", "", "lidar.port", "missing"},
        Broken{"baud", "baud: 256000", "baud: 9600", "lidar.baud", "115200, 256000"},
        Broken{"unknown_lidar_key", "baud: 256000", "baud: 256000, rpm: 600", "lidar.rpm",
               "unknown key"},
        Broken{"camera_type", "type: opencv", "type: gige", "camera.type", "opencv or ros2"},
        Broken{"width", "width: 640", "width: -1", "camera.width", "size in pixels"},
        Broken{"fps", "fps: 30", "fps: 0", "camera.fps", "(0, 240]"},
        Broken{"no_source", "source: /dev/video0, ", "", "camera.source", "missing"},
        Broken{"joints_ros2_no_command", "joints: {type: fixed}", "joints: {type: ros2}",
               "joints.command", "missing"},
        Broken{"domain", "domain: 7", "domain: 233", "ros2.domain", "0..232"},
        Broken{"namespace", "namespace: robot1", "namespace: \"robot 1\"", "ros2.namespace",
               "outside"},
        Broken{"topic", "odom: odom", "odom: \"od om\"", "base.odom", "outside"},
        Broken{"unknown_top_key", "joints: {type: fixed}", "joints: {type: fixed}\narm: {}",
               "arm", "unknown key"}),
    [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace clickgo::test
