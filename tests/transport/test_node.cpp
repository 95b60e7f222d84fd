/// @file test_node.cpp
/// @brief Node options, teardown (no /dev/shm leftovers), callback isolation, signals.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>

#include "clickgo/transport/shutdown.hpp"
#include "process_util.hpp"
#include "transport_test_util.hpp"

namespace clickgo::transport {
namespace {

using test::loopbackOptions;
using test::Mailbox;
using test::waitUntil;
using test::writeUntilReceived;

std::string errorOf(const NodeOptions& o) {
  try {
    Node node(o);
  } catch (const TransportError& e) {
    return e.what();
  }
  return "";
}

TEST(NodeOptions, DomainOutsideZeroTo232IsRefused) {
  auto o = loopbackOptions(20, "webot_1");
  o.domain_id = 233;  // Fast DDS would exit() the process
  EXPECT_NE(errorOf(o).find("domain_id 233"), std::string::npos) << errorOf(o);
  o.domain_id = -1;
  EXPECT_NE(errorOf(o).find("domain_id -1"), std::string::npos);
  o.domain_id = 232;
  EXPECT_EQ(errorOf(o), "");
}

TEST(NodeOptions, RobotIdCharset) {
  auto o = loopbackOptions(21, "robot.one");
  EXPECT_NE(errorOf(o).find("robot_id"), std::string::npos);
  o.robot_id = "robot one";
  EXPECT_NE(errorOf(o).find("robot_id"), std::string::npos);
  o.robot_id = std::string(65, 'a');
  EXPECT_NE(errorOf(o).find("robot_id"), std::string::npos);
  o.robot_id = "Webot_1-b";
  EXPECT_EQ(errorOf(o), "");
}

TEST(NodeOptions, LeaseMustBePositiveAndFinite) {
  auto o = loopbackOptions(21, "webot_1");
  o.lease_duration_s = 0.0;
  EXPECT_NE(errorOf(o).find("lease_duration_s"), std::string::npos);
  o.lease_duration_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(errorOf(o).find("lease_duration_s"), std::string::npos);
}

TEST(NodeOptions, PerRobotTopicsNeedARobotId) {
  Node discovery(loopbackOptions(22, ""));
  EXPECT_THROW(discovery.createWriter<VideoFrame>(), TransportError);
  EXPECT_THROW(discovery.createReader<CmdGoal>({}), TransportError);
  EXPECT_NO_THROW(discovery.createReader<RobotAnnouncement>({}));
}

TEST(NodeOptions, MissingSecurityFileIsNamed) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("clickgo_sec_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (const char* f :
       {"identity_ca.pem", "cert.pem", "key.pem", "permissions_ca.pem", "governance.p7s"}) {
    std::ofstream(dir / f) << "x";
  }
  auto o = loopbackOptions(23, "webot_1");
  o.security_dir = dir.string();
  const std::string e = errorOf(o);
  EXPECT_NE(e.find("permissions.p7s"), std::string::npos) << e;
  std::filesystem::remove(dir / "cert.pem");
  EXPECT_NE(errorOf(o).find("cert.pem"), std::string::npos) << errorOf(o);
  std::filesystem::remove_all(dir);
  EXPECT_NE(errorOf(o).find("not a directory"), std::string::npos) << errorOf(o);
}

TEST(Logging, NothingGoesToStdout) {
  // stdout carries the agent's JSON event stream (--log-json): the transport's warnings and
  // Fast DDS's own errors must go to stderr.
  const auto dir =
      std::filesystem::temp_directory_path() / ("clickgo_junk_sec_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (const char* f : {"identity_ca.pem", "cert.pem", "key.pem", "permissions_ca.pem",
                        "governance.p7s", "permissions.p7s"}) {
    std::ofstream(dir / f) << "not a certificate";
  }
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  {
    Node node(loopbackOptions(27, "webot_1"));
    auto writer = node.createWriter<Scan>();
    Scan scan;
    scan.angles_rad.assign(20000, 0.0f);
    EXPECT_FALSE(writer->write(scan));
    auto o = loopbackOptions(27, "webot_1");
    o.security_dir = dir.string();
    EXPECT_THROW(Node secured(o), TransportError);  // Fast DDS logs errors on the way
    waitUntil([] { return false; }, 0.3);           // its log thread is asynchronous
  }
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  std::filesystem::remove_all(dir);
  EXPECT_EQ(out, "");
  EXPECT_NE(err.find("refused to send an oversized sample"), std::string::npos) << err;
}

TEST(Topics, NamesFollowTheContract) {
  EXPECT_STREQ(topicName(TopicId::robots), "clickgo/robots");
  EXPECT_STREQ(topicName(TopicId::video), "clickgo/video");
  EXPECT_STREQ(topicName(TopicId::robot_description), "clickgo/robot_description");
  EXPECT_STREQ(topicName(TopicId::odometry), "clickgo/odometry");
  EXPECT_STREQ(topicName(TopicId::scan), "clickgo/scan");
  EXPECT_STREQ(topicName(TopicId::nav_status), "clickgo/nav_status");
  EXPECT_STREQ(topicName(TopicId::path), "clickgo/path");
  EXPECT_STREQ(topicName(TopicId::cmd_velocity), "clickgo/cmd_velocity");
  EXPECT_STREQ(topicName(TopicId::cmd_goal), "clickgo/cmd_goal");
  EXPECT_STREQ(topicName(TopicId::cmd_control), "clickgo/cmd_control");
  EXPECT_STREQ(topicName(TopicId::heartbeat), "clickgo/heartbeat");
}

TEST(Callbacks, AnExceptionInOnDataIsContained) {
  Node agent(loopbackOptions(24, "webot_1", "agent"));
  Node console(loopbackOptions(24, "webot_1", "console"));
  std::atomic<int> calls{0};
  ReaderCallbacks<Heartbeat> cb;
  cb.on_data = [&calls](const Heartbeat&) {
    ++calls;
    throw std::runtime_error("user bug");
  };
  auto reader = agent.createReader<Heartbeat>(cb);
  auto writer = console.createWriter<Heartbeat>();
  ASSERT_TRUE(waitUntil([&] { return writer->matchedReaders() > 0; }));
  // Every sample still reaches the callback: the throw did not break the reader.
  ASSERT_TRUE(waitUntil([&] {
    writer->write(Heartbeat{"c", 1, 0.0, 0, 0.0, 0.0});
    return calls.load() >= 3;
  }));
}

TEST(Teardown, WritersAndReadersMayOutliveTheirNode) {
  auto node = std::make_unique<Node>(loopbackOptions(25, "webot_1"));
  auto writer = node->createWriter<Odometry>();
  auto reader = node->createReader<Odometry>({});
  node.reset();
  EXPECT_FALSE(writer->write(Odometry{}));
  writer.reset();
  reader.reset();
}

TEST(Teardown, NoShmLeftoversAfterTheNodesAreDestroyed) {
  if (!std::filesystem::is_directory("/dev/shm")) {
    GTEST_SKIP() << "no /dev/shm on this machine";
  }
  std::set<std::string> ours;
  {
    Node agent(loopbackOptions(26, "webot_1", "agent"));
    Node console(loopbackOptions(26, "webot_1", "console"));
    Mailbox<VideoFrame> box;
    auto reader = console.createReader<VideoFrame>(box.callbacks());
    auto writer = agent.createWriter<VideoFrame>();
    ASSERT_TRUE(waitUntil([&] { return writer->matchedReaders() > 0; }));
    VideoFrame frame;
    frame.data.assign(100000, 0x55);
    ASSERT_TRUE(writeUntilReceived(*writer, frame, box));
    ours = test_support::shmFilesOf(::getpid());
    // The nodes exchanged data over SHM, so this process must map some segments.
    ASSERT_FALSE(ours.empty()) << "no Fast DDS shared memory mapped: SHM transport not used?";
  }
  EXPECT_TRUE(test_support::shmFilesOf(::getpid()).empty());
  for (const auto& f : ours) {
    EXPECT_FALSE(std::filesystem::exists(f)) << f << " left behind";
  }
}

TEST(Shutdown, SignalsAndRequestsSetTheFlag) {
  // The flag is process-wide and never reset: one test checks every way of setting it, with
  // a child process for each signal so each starts from a clear flag.
  for (const int sig : {SIGINT, SIGTERM, 0}) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      // Child: only async-signal-safe work and our own flag.
      bool ok = !shutdownRequested() && !waitForShutdown(0.01);
      installShutdownHandlers();
      installShutdownHandlers();  // idempotent
      if (sig != 0) {
        ok = ok && std::raise(sig) == 0;  // handled: the process lives on
      } else {
        requestShutdown();
      }
      ok = ok && shutdownRequested() && waitForShutdown(5.0);
      ::_exit(ok ? 0 : 1);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status)) << "signal " << sig << " killed the process";
    EXPECT_EQ(WEXITSTATUS(status), 0) << "signal " << sig;
  }
}

TEST(Shutdown, ASecondSignalEndsTheProcess) {
  for (const int sig : {SIGINT, SIGTERM}) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      installShutdownHandlers();
      std::raise(sig);  // handled: the flag
      const bool ok = shutdownRequested();
      std::raise(sig);  // the default action: the process ends here
      ::_exit(ok ? 3 : 1);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status)) << "a second signal " << sig << " was swallowed";
    EXPECT_EQ(WTERMSIG(status), sig);
  }
}

}  // namespace
}  // namespace clickgo::transport
