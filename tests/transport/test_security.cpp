/// @file test_security.cpp
/// @brief DDS Security (PKI-DH, Access-Permissions, AES-GCM) with the files made by
/// scripts/dds-certs.sh: a secured pair talks, an unsecured node neither sees nor drives,
/// a console drives only the robots it is granted, an agent publishes only as its own robot,
/// only agents announce, keys and directories are private, bad names are refused.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "transport_test_util.hpp"

namespace clickgo::transport {
namespace {

using test::loopbackOptions;
using test::Mailbox;
using test::waitUntil;
using test::writeUntilReceived;

struct ScriptRun {
  int status = -1;     ///< exit status, -1 if it did not exit normally
  std::string output;  ///< stdout and stderr
};

/// Runs `prefix scripts/dds-certs.sh args` in a shell (args are shell words).
ScriptRun runScript(const std::string& args, const std::string& prefix = "") {
  const std::string cmd =
      prefix + std::string(CLICKGO_SOURCE_DIR) + "/scripts/dds-certs.sh " + args + " 2>&1";
  ScriptRun run;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) {
    return run;
  }
  char buffer[512];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) {
    run.output.append(buffer, n);
  }
  const int status = ::pclose(pipe);
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

/// Permission bits of path (as stat -c %a prints them, in octal), -1 if it does not exist.
int modeOf(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    return -1;
  }
  return static_cast<int>(st.st_mode & 0777);
}

/// Two robots, a console for each, and one console without a robot list (granted robot.*).
constexpr const char* kIdentities =
    "agent:webot_1 agent:webot_2 console:op1=webot_1 console:op2=webot_2 console:any";

class Security : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::system("command -v openssl > /dev/null 2>&1") != 0) {
      GTEST_SKIP() << "openssl not installed: cannot make test certificates";
    }
    dir_ = std::filesystem::temp_directory_path() / ("clickgo_certs_" + std::to_string(::getpid()));
    const auto run = runScript(dir_.string() + " " + kIdentities);
    ASSERT_EQ(run.status, 0) << run.output;
    script_output_ = run.output;
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  /// Options of a node on robot_id's partition with the files of identity.
  NodeOptions secured(int offset, const std::string& identity, const std::string& robot_id) const {
    auto o = loopbackOptions(offset, robot_id, identity);
    o.security_dir = (dir_ / identity).string();
    return o;
  }
  std::filesystem::path dir_;
  std::string script_output_;
};

CmdGoal goal(std::uint64_t id) {
  CmdGoal g;
  g.stamp_s = 1.0;
  g.goal_id = id;
  g.frame_id = 1;
  g.u_px = 10.0;
  g.v_px = 20.0;
  return g;
}

TEST_F(Security, ASecuredPairTalksAndAnUnsecuredNodeHearsNothing) {
  Node agent(secured(40, "webot_1", "webot_1"));
  Node console(secured(40, "op1", "webot_1"));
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
  EXPECT_TRUE(writeUntilReceived(*goal_writer, goal(7), goals));
  // The unsecured participant never matched and received nothing.
  EXPECT_EQ(stolen_reader->matchedWriters(), 0);
  EXPECT_EQ(stolen.count(), 0u);
}

TEST_F(Security, AConsoleMayNotPublishTheRobotsStreams) {
  Node console(secured(41, "op1", "webot_1"));
  EXPECT_THROW(console.createWriter<VideoFrame>(), TransportError);
  EXPECT_THROW(console.createWriter<RobotDescription>(), TransportError);
  EXPECT_THROW(console.createWriter<Odometry>(), TransportError);
  EXPECT_THROW(console.createWriter<Scan>(), TransportError);
  EXPECT_THROW(console.createWriter<NavStatus>(), TransportError);
  EXPECT_THROW(console.createWriter<Path>(), TransportError);
  // What a console is for: commands and heartbeats to its robot.
  EXPECT_NO_THROW(console.createWriter<CmdVelocity>());
  EXPECT_NO_THROW(console.createWriter<CmdGoal>());
  EXPECT_NO_THROW(console.createWriter<CmdControl>());
  EXPECT_NO_THROW(console.createWriter<Heartbeat>());
}

TEST_F(Security, ACertificateFromAnotherCaIsRefused) {
  const auto other = dir_.string() + "_other";
  const auto run = runScript(other + " agent:webot_1");
  ASSERT_EQ(run.status, 0) << run.output;
  // The other CA's identity with this CA's trust anchors: not a valid identity here.
  std::filesystem::copy_file(other + "/webot_1/cert.pem", dir_ / "webot_1/cert.pem",
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(other + "/webot_1/key.pem", dir_ / "webot_1/key.pem",
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::remove_all(other);
  EXPECT_THROW(Node(secured(42, "webot_1", "webot_1")), TransportError);
}

TEST_F(Security, AConsoleDrivesOnlyTheRobotsItIsGranted) {
  Node agent_1(secured(43, "webot_1", "webot_1"));
  Node agent_2(secured(43, "webot_2", "webot_2"));
  Node op1_on_1(secured(43, "op1", "webot_1"));
  Node op1_on_2(secured(43, "op1", "webot_2"));  // op1 is granted webot_1 only

  Mailbox<CmdGoal> goals_1;
  Mailbox<CmdGoal> goals_2;
  auto reader_1 = agent_1.createReader<CmdGoal>(goals_1.callbacks());
  auto reader_2 = agent_2.createReader<CmdGoal>(goals_2.callbacks());

  // Fast DDS refuses the endpoints locally: the partition robot.webot_2 is not in op1's grant.
  EXPECT_THROW(op1_on_2.createWriter<CmdGoal>(), TransportError);
  EXPECT_THROW(op1_on_2.createWriter<CmdVelocity>(), TransportError);
  EXPECT_THROW(op1_on_2.createWriter<CmdControl>(), TransportError);
  EXPECT_THROW(op1_on_2.createWriter<Heartbeat>(), TransportError);
  // ... and it does not see webot_2 either.
  EXPECT_THROW(op1_on_2.createReader<Odometry>(ReaderCallbacks<Odometry>{}), TransportError);
  EXPECT_THROW(op1_on_2.createReader<VideoFrame>(ReaderCallbacks<VideoFrame>{}), TransportError);

  // On the robot it is granted, it drives.
  auto writer_1 = op1_on_1.createWriter<CmdGoal>();
  EXPECT_TRUE(writeUntilReceived(*writer_1, goal(11), goals_1));
  EXPECT_EQ(goals_1.samples().front().goal_id, 11u);
  EXPECT_EQ(reader_2->matchedWriters(), 0);
  EXPECT_EQ(goals_2.count(), 0u);
}

TEST_F(Security, AnAgentPublishesOnlyAsItsOwnRobot) {
  Node impostor(secured(44, "webot_1", "webot_2"));  // webot_1's identity on webot_2's partition
  EXPECT_THROW(impostor.createWriter<Odometry>(), TransportError);
  EXPECT_THROW(impostor.createWriter<VideoFrame>(), TransportError);
  EXPECT_THROW(impostor.createWriter<NavStatus>(), TransportError);
  EXPECT_THROW(impostor.createWriter<Heartbeat>(), TransportError);
  EXPECT_THROW(impostor.createReader<CmdGoal>(ReaderCallbacks<CmdGoal>{}), TransportError);

  // The real webot_2 reaches its console; the impostor's node is not among its peers.
  Node agent_2(secured(44, "webot_2", "webot_2"));
  Node op2(secured(44, "op2", "webot_2"));
  Mailbox<Odometry> odom;
  auto reader = op2.createReader<Odometry>(odom.callbacks());
  auto writer = agent_2.createWriter<Odometry>();
  EXPECT_TRUE(writeUntilReceived(*writer, Odometry{1.0, {2.0, 3.0, 0.5}, 0.1, 0.0}, odom));
  EXPECT_EQ(reader->matchedWriters(), 1);
}

TEST_F(Security, OnlyAnAgentMayAnnounceARobot) {
  Node op1(secured(45, "op1", "webot_1"));
  Node op1_discovery(secured(45, "op1", ""));
  Node any(secured(45, "any", "webot_1"));
  Node agent(secured(45, "webot_1", "webot_1"));
  EXPECT_THROW(op1.createWriter<RobotAnnouncement>(), TransportError);
  EXPECT_THROW(op1_discovery.createWriter<RobotAnnouncement>(), TransportError);
  EXPECT_THROW(any.createWriter<RobotAnnouncement>(), TransportError);
  EXPECT_THROW(any.createWriter<VideoFrame>(), TransportError);
  EXPECT_NO_THROW(op1_discovery.createReader<RobotAnnouncement>(ReaderCallbacks<RobotAnnouncement>{}));
  EXPECT_NO_THROW(agent.createWriter<RobotAnnouncement>());
  // And the reverse: an agent does not command a robot, not even itself.
  EXPECT_THROW(agent.createWriter<CmdGoal>(), TransportError);
  EXPECT_THROW(agent.createWriter<CmdVelocity>(), TransportError);
  // It reads the announcements (it will not start beside another agent of its id).
  EXPECT_NO_THROW(agent.createReader<RobotAnnouncement>(ReaderCallbacks<RobotAnnouncement>{}));
}

TEST_F(Security, AnUnauthenticatedParticipantNeitherSeesNorDrives) {
  Node agent(secured(46, "webot_1", "webot_1"));
  Node console(secured(46, "op1", "webot_1"));
  Node outsider(loopbackOptions(46, "webot_1", "outsider"));
  Node outsider_discovery(loopbackOptions(46, "", "outsider-discovery"));

  Mailbox<Odometry> odom;
  Mailbox<NavStatus> status;
  Mailbox<Odometry> stolen_odom;
  Mailbox<NavStatus> stolen_status;
  Mailbox<RobotAnnouncement> stolen_robots;
  Mailbox<CmdGoal> goals;
  Mailbox<CmdVelocity> velocities;
  auto odom_reader = console.createReader<Odometry>(odom.callbacks());
  auto status_reader = console.createReader<NavStatus>(status.callbacks());
  auto stolen_odom_reader = outsider.createReader<Odometry>(stolen_odom.callbacks());
  auto stolen_status_reader = outsider.createReader<NavStatus>(stolen_status.callbacks());
  auto stolen_robots_reader =
      outsider_discovery.createReader<RobotAnnouncement>(stolen_robots.callbacks());
  auto goal_reader = agent.createReader<CmdGoal>(goals.callbacks());
  auto velocity_reader = agent.createReader<CmdVelocity>(velocities.callbacks());
  auto odom_writer = agent.createWriter<Odometry>();
  auto status_writer = agent.createWriter<NavStatus>();
  auto announcer = agent.createWriter<RobotAnnouncement>();
  auto outsider_goal = outsider.createWriter<CmdGoal>();
  auto outsider_velocity = outsider.createWriter<CmdVelocity>();

  // The secured console does get the robot's streams (so the links are up).
  EXPECT_TRUE(writeUntilReceived(*odom_writer, Odometry{1.0, {2.0, 3.0, 0.5}, 0.1, 0.0}, odom));
  NavStatus s;
  s.goal_id = 3;
  EXPECT_TRUE(writeUntilReceived(*status_writer, s, status));
  ASSERT_TRUE(announcer->write(RobotAnnouncement{"webot_1", "Webot", "webot", {}}));

  // The outsider writes goals and velocities for 1.5 s while the robot keeps publishing.
  CmdVelocity v;
  v.v_mps = 0.3;
  v.deadman = true;
  for (int i = 0; i < 30; ++i) {
    outsider_goal->write(goal(100 + static_cast<std::uint64_t>(i)));
    v.seq = static_cast<std::uint64_t>(i);
    outsider_velocity->write(v);
    odom_writer->write(Odometry{1.0, {2.0, 3.0, 0.5}, 0.1, 0.0});
    status_writer->write(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(goals.count(), 0u);
  EXPECT_EQ(velocities.count(), 0u);
  EXPECT_EQ(goal_reader->matchedWriters(), 0);
  EXPECT_EQ(velocity_reader->matchedWriters(), 0);
  EXPECT_EQ(outsider_goal->matchedReaders(), 0);
  EXPECT_EQ(stolen_odom.count(), 0u);
  EXPECT_EQ(stolen_status.count(), 0u);
  EXPECT_EQ(stolen_robots.count(), 0u);
  EXPECT_EQ(stolen_odom_reader->matchedWriters(), 0);
  EXPECT_EQ(stolen_robots_reader->matchedWriters(), 0);
}

TEST_F(Security, AConsoleWithoutARobotListDrivesEveryRobotAndIsWarnedAbout) {
  EXPECT_NE(script_output_.find("warning: console 'any'"), std::string::npos) << script_output_;
  EXPECT_NE(script_output_.find("every robot"), std::string::npos) << script_output_;
  EXPECT_EQ(script_output_.find("warning: console 'op1'"), std::string::npos) << script_output_;
  Node agent_2(secured(47, "webot_2", "webot_2"));
  Node any(secured(47, "any", "webot_2"));
  Mailbox<CmdGoal> goals;
  auto reader = agent_2.createReader<CmdGoal>(goals.callbacks());
  auto writer = any.createWriter<CmdGoal>();
  EXPECT_TRUE(writeUntilReceived(*writer, goal(21), goals));
}

TEST_F(Security, KeysAndDirectoriesArePrivate) {
  EXPECT_EQ(modeOf(dir_), 0700);
  EXPECT_EQ(modeOf(dir_ / "ca"), 0700);
  EXPECT_EQ(modeOf(dir_ / "ca/ca_key.pem"), 0600);
  for (const char* identity : {"webot_1", "webot_2", "op1", "op2", "any"}) {
    SCOPED_TRACE(identity);
    EXPECT_EQ(modeOf(dir_ / identity), 0700);
    EXPECT_EQ(modeOf(dir_ / identity / "key.pem"), 0600);
    // Certificates and signed documents are private too (docs/SECURITY.md).
    for (const char* file : {"cert.pem", "identity_ca.pem", "permissions_ca.pem", "governance.p7s",
                             "permissions.p7s"}) {
      EXPECT_EQ(modeOf(dir_ / identity / file), 0600) << file;
    }
  }
  // A run over an earlier one with loose modes and a loose umask leaves no key readable.
  const auto again = dir_.string() + "_again";
  std::filesystem::create_directories(again + "/ca");
  std::filesystem::create_directories(again + "/webot_1");
  for (const auto* file : {"/ca/ca_key.pem", "/webot_1/key.pem"}) {
    std::FILE* f = std::fopen((again + file).c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fclose(f);
    ::chmod((again + file).c_str(), 0644);
  }
  ::chmod(again.c_str(), 0755);
  ::chmod((again + "/ca").c_str(), 0755);
  const auto run = runScript(again + " agent:webot_1", "umask 022 && ");
  EXPECT_EQ(run.status, 0) << run.output;
  EXPECT_EQ(modeOf(again), 0700);
  EXPECT_EQ(modeOf(again + "/ca"), 0700);
  EXPECT_EQ(modeOf(again + "/ca/ca_key.pem"), 0600);
  EXPECT_EQ(modeOf(again + "/webot_1"), 0700);
  EXPECT_EQ(modeOf(again + "/webot_1/key.pem"), 0600);
  std::filesystem::remove_all(again);
}

TEST_F(Security, TheScriptRefusesBadNamesAndKeepsItsDefaults) {
  const auto bad = dir_.string() + "_bad";
  for (const char* args : {"agent:", "agent:robot.one", "'agent:a b'", "agent:x=y", "console:",
                           "console:op1=", "console:op1=a,,b", "'console:op1=a*'",
                           "console:op1=webot_1,robot.2", "boss:x", "webot_1", "agent:ca",
                           "agent:a console:a"}) {
    SCOPED_TRACE(args);
    const auto run = runScript(bad + " " + args);
    EXPECT_EQ(run.status, 2) << run.output;
    EXPECT_FALSE(run.output.empty());
    EXPECT_FALSE(std::filesystem::exists(bad));  // nothing written on bad input
  }
  std::filesystem::remove_all(bad);
  EXPECT_EQ(runScript("").status, 2);

  // Default: robot "agent" and console "console" granted that robot only (no warning).
  const auto plain = dir_.string() + "_default";
  const auto run = runScript(plain);
  EXPECT_EQ(run.status, 0) << run.output;
  EXPECT_EQ(run.output.find("warning"), std::string::npos) << run.output;
  EXPECT_TRUE(std::filesystem::exists(plain + "/agent/permissions.p7s"));
  EXPECT_TRUE(std::filesystem::exists(plain + "/console/permissions.p7s"));
  // Old-style names still work: agent:NAME is robot NAME, console:NAME gets robot.* and a warning.
  const auto old_style = runScript(plain + " agent:agent console:console");
  EXPECT_EQ(old_style.status, 0) << old_style.output;
  EXPECT_NE(old_style.output.find("warning: console 'console'"), std::string::npos);
  std::filesystem::remove_all(plain);
}

}  // namespace
}  // namespace clickgo::transport
