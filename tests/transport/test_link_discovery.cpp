/// @file test_link_discovery.cpp
/// @brief Discovery through servers: two UDP clients of a fast-discovery-server (spawned on
/// 127.0.0.1 at a free port) and of a ClickGo node in mode server find each other through
/// the server and then exchange data directly; two TCP consoles of a robot that is their
/// discovery server.

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "link_test_util.hpp"
#include "process_util.hpp"

namespace clickgo::transport {
namespace {

using test::freeUdpPort;
using test::loopbackAt;
using test::Mailbox;
using test::waitUntil;
using test::writeUntilReceived;
using Clock = std::chrono::steady_clock;

constexpr const char* kDiscoveryServer = "/usr/bin/fast-discovery-server";

std::string testRobotId() {
  return ::testing::UnitTest::GetInstance()->current_test_info()->name();
}

test_support::SpawnOptions quiet() {
  test_support::SpawnOptions o;
  o.quiet = true;
  return o;
}

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// A client of the discovery servers at `servers` (ids from server_id).
NodeOptions clientOf(int offset, const std::string& name, LinkTransport transport,
                     std::vector<LinkEndpoint> servers, int server_id) {
  NodeOptions o = test::loopbackOptions(offset, testRobotId(), name);
  o.link.transport = transport;
  o.link.discovery.mode = DiscoveryMode::client;
  o.link.discovery.servers = std::move(servers);
  o.link.discovery.server_id = server_id;
  return o;
}

/// Two clients exchange a large frame one way and a command the other.
void clientsTalk(Node& robot, Node& console, const char* what) {
  const auto t0 = Clock::now();
  Mailbox<VideoFrame> video;
  auto video_reader = console.createReader<VideoFrame>(video.callbacks());
  auto video_writer = robot.createWriter<VideoFrame>();
  VideoFrame f;
  f.frame_id = 11;
  f.data.assign(120 * 1024, 0x5a);
  ASSERT_TRUE(writeUntilReceived(*video_writer, f, video, 15.0)) << what;
  std::printf("[figure] %s: first frame %.3f s after the readers and writers were made\n", what,
              since(t0));
  EXPECT_EQ(video.samples().front().data, f.data);
  Mailbox<CmdVelocity> commands;
  auto command_reader = robot.createReader<CmdVelocity>(commands.callbacks());
  auto command_writer = console.createWriter<CmdVelocity>();
  EXPECT_TRUE(
      writeUntilReceived(*command_writer, CmdVelocity{1.0, 1, 0.1, 0.0, true}, commands, 10.0))
      << what;
}

TEST(DiscoveryServer, TwoUdpClientsOfFastDiscoveryServerTalk) {
  if (!test_support::fileExists(kDiscoveryServer)) {
    GTEST_SKIP() << kDiscoveryServer << " is not installed (Debian package fastdds-tools)";
  }
  const int port = freeUdpPort();
  test_support::Child server = test_support::spawn(
      {kDiscoveryServer, "-i", "3", "-l", "127.0.0.1", "-p", std::to_string(port)}, quiet());
  ASSERT_GT(server.pid, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let it bind its port
  {
    Node robot(clientOf(35, "robot", LinkTransport::udp, {loopbackAt(port)}, 3));
    Node console(clientOf(35, "console", LinkTransport::udp, {loopbackAt(port)}, 3));
    clientsTalk(robot, console, "udp clients of fast-discovery-server");
  }
  EXPECT_EQ(server.signalAndWait(SIGINT, 10.0), 0);
}

TEST(DiscoveryServer, AClientWithTheWrongServerIdFindsNobody) {
  if (!test_support::fileExists(kDiscoveryServer)) {
    GTEST_SKIP() << kDiscoveryServer << " is not installed (Debian package fastdds-tools)";
  }
  const int port = freeUdpPort();
  test_support::Child server = test_support::spawn(
      {kDiscoveryServer, "-i", "4", "-l", "127.0.0.1", "-p", std::to_string(port)}, quiet());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  {
    Node robot(clientOf(36, "robot", LinkTransport::udp, {loopbackAt(port)}, 4));
    Node lost(clientOf(36, "console", LinkTransport::udp, {loopbackAt(port)}, 5));
    Mailbox<Odometry> box;
    auto reader = lost.createReader<Odometry>(box.callbacks());
    auto writer = robot.createWriter<Odometry>();
    EXPECT_FALSE(waitUntil([&] { return writer->matchedReaders() > 0; }, 3.0));
  }
  EXPECT_EQ(server.signalAndWait(SIGINT, 10.0), 0);
}

TEST(DiscoveryServer, TwoUdpClientsOfAClickGoServerTalk) {
  const int port = freeUdpPort();
  NodeOptions s = test::loopbackOptions(37, testRobotId(), "server");
  s.link.discovery.mode = DiscoveryMode::server;
  s.link.discovery.server_id = 1;
  s.link.discovery.listen = loopbackAt(port);
  Node server(s);
  Node robot(clientOf(37, "robot", LinkTransport::udp, {loopbackAt(port)}, 1));
  Node console(clientOf(37, "console", LinkTransport::udp, {loopbackAt(port)}, 1));
  clientsTalk(robot, console, "udp clients of a ClickGo server");
}

TEST(DiscoveryServer, TwoTcpConsolesOfARobotThatIsTheirDiscoveryServer) {
  // Over TCP a discovery server only introduces its clients, who must then connect to each
  // other; Fast DDS 2.9.1 confuses two nodes that both listen and connect to each other, so
  // the robust set-up is the robot as the (listening) server of its client-only consoles.
  test::Wan wan;  // the consoles reach the robot through a relay: see test_link.cpp
  NodeOptions s = wan.listener(38, testRobotId(), "robot");
  s.link.discovery.mode = DiscoveryMode::server;
  s.link.discovery.server_id = 2;
  Node robot(s);
  Node console_a(clientOf(38, "console-a", LinkTransport::tcp, {loopbackAt(wan.relay.port())}, 2));
  Node console_b(clientOf(38, "console-b", LinkTransport::tcp, {loopbackAt(wan.relay.port())}, 2));
  clientsTalk(robot, console_a, "tcp console of a robot that is its discovery server");
  clientsTalk(robot, console_b, "second tcp console of that robot");
}

}  // namespace
}  // namespace clickgo::transport
