/// @file test_security.cpp
/// @brief DDS Security (PKI-DH, Access-Permissions, AES-GCM) with the files made by
/// scripts/dds-certs.sh: a secured pair talks, an unsecured node hears nothing, and a
/// console may not publish the robot's streams.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "transport_test_util.hpp"

namespace clickgo::transport {
namespace {

using test::loopbackOptions;
using test::Mailbox;
using test::waitUntil;
using test::writeUntilReceived;

class Security : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::system("command -v openssl > /dev/null 2>&1") != 0) {
      GTEST_SKIP() << "openssl not installed: cannot make test certificates";
    }
    dir_ = std::filesystem::temp_directory_path() / ("clickgo_certs_" + std::to_string(::getpid()));
    const std::string cmd = std::string(CLICKGO_SOURCE_DIR) + "/scripts/dds-certs.sh " +
                            dir_.string() + " agent:agent console:console > /dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  NodeOptions secured(int offset, const std::string& identity) const {
    auto o = loopbackOptions(offset, "webot_1", identity);
    o.security_dir = (dir_ / identity).string();
    return o;
  }
  std::filesystem::path dir_;
};

TEST_F(Security, ASecuredPairTalksAndAnUnsecuredNodeHearsNothing) {
  Node agent(secured(40, "agent"));
  Node console(secured(40, "console"));
  Node outsider(loopbackOptions(40, "webot_1", "outsider"));

  Mailbox<Odometry> odom;
  Mailbox<Odometry> stolen;
  Mailbox<RobotAnnouncement> robots;
  Mailbox<CmdGoal> goals;
  auto odom_reader = console.createReader<Odometry>(odom.callbacks());
  auto stolen_reader = outsider.createReader<Odometry>(stolen.callbacks());
  auto robots_reader = console.createReader<RobotAnnouncement>(robots.callbacks());
  auto goal_reader = agent.createReader<CmdGoal>(goals.callbacks());
  auto odom_writer = agent.createWriter<Odometry>();
  auto announcer = agent.createWriter<RobotAnnouncement>();
  auto goal_writer = console.createWriter<CmdGoal>();

  ASSERT_TRUE(waitUntil([&] { return odom_writer->matchedReaders() == 1; }, 5.0));
  EXPECT_TRUE(writeUntilReceived(*odom_writer, Odometry{1.0, {2.0, 3.0, 0.5}, 0.1, 0.0}, odom));
  EXPECT_DOUBLE_EQ(odom.samples().front().pose.y_m, 3.0);
  ASSERT_TRUE(announcer->write(RobotAnnouncement{"webot_1", "Webot", "webot", {}}));
  EXPECT_TRUE(waitUntil([&] { return robots.count() == 1; }, 3.0));
  EXPECT_TRUE(writeUntilReceived(*goal_writer, CmdGoal{1.0, 7, 1, 1.0, 2.0, false, 0.0}, goals));
  // The unsecured participant never matched and received nothing.
  EXPECT_EQ(stolen_reader->matchedWriters(), 0);
  EXPECT_EQ(stolen.count(), 0u);
}

TEST_F(Security, AConsoleMayNotPublishTheRobotsStreams) {
  Node console(secured(41, "console"));
  EXPECT_THROW(console.createWriter<VideoFrame>(), TransportError);
  EXPECT_NO_THROW(console.createWriter<CmdVelocity>());
}

TEST_F(Security, ACertificateFromAnotherCaIsRefused) {
  const auto other = dir_.string() + "_other";
  const std::string cmd = std::string(CLICKGO_SOURCE_DIR) + "/scripts/dds-certs.sh " + other +
                          " agent:agent > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  // The other CA's identity with this CA's trust anchors: not a valid identity here.
  std::filesystem::copy_file(other + "/agent/cert.pem", dir_ / "agent/cert.pem",
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(other + "/agent/key.pem", dir_ / "agent/key.pem",
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::remove_all(other);
  EXPECT_THROW(Node(secured(42, "agent")), TransportError);
}

}  // namespace
}  // namespace clickgo::transport
