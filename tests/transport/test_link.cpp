/// @file test_link.cpp
/// @brief Link profile tcp: real participants over TCP on 127.0.0.1 (one listening, one
/// client only): every message type, large frames, two clients of one process, a client
/// started before its listener; TLS (certificates made by openssl); DDS Security on top.
///
/// The clients reach the listening node through a relay on 127.0.0.1 with 25 ms of latency
/// each way (test::Wan): on a direct loopback connection Fast DDS 2.9.1's TCP handshake
/// races itself and a few connections in a hundred never carry data (link_profile.hpp).

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <random>
#include <thread>

#include "link_test_util.hpp"
#include "temp_dir.hpp"

namespace clickgo::transport {
namespace {

using test::establishedOn;
using test::freeTcpPort;
using test::loopbackAt;
using test::Mailbox;
using test::tcpOptions;
using test::waitUntil;
using test::writeUntilReceived;

std::string testRobotId() {
  return ::testing::UnitTest::GetInstance()->current_test_info()->name();
}

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Sends one message from `from` to `to` and returns what arrived.
template <class M>
M roundTrip(Node& from, Node& to, const M& sent, double timeout_s = 10.0) {
  Mailbox<M> box;
  auto reader = to.createReader<M>(box.callbacks());
  auto writer = from.createWriter<M>();
  EXPECT_TRUE(waitUntil([&] { return writer->matchedReaders() > 0; }, timeout_s))
      << topicName(TopicOf<M>::id);
  EXPECT_TRUE(writeUntilReceived(*writer, sent, box, timeout_s)) << topicName(TopicOf<M>::id);
  const auto got = box.samples();
  return got.empty() ? M{} : got.front();
}

VideoFrame bigFrame(std::size_t bytes, std::uint64_t id) {
  VideoFrame f;
  f.frame_id = id;
  f.stamp_s = 1765600000.5;
  f.width_px = 1280;
  f.height_px = 720;
  f.data.resize(bytes);
  std::mt19937 rng(static_cast<unsigned>(id));
  for (auto& b : f.data) {
    b = static_cast<std::uint8_t>(rng());
  }
  f.joints_deg = {{"pan", -12.5}, {"tilt", 20.25}};
  f.odom_pose = {1.5, -2.25, 0.75};
  return f;
}

RobotDescription description(const std::string& robot_id) {
  RobotDescription d;
  d.robot_id = robot_id;
  d.robot.name = "webot";
  d.robot.footprint_m = {{0.25, 0.22}, {-0.25, 0.22}, {-0.25, -0.22}, {0.25, -0.22}};
  d.robot.camera.camera_name = "webot_camera";
  d.robot.camera.width_px = 640;
  d.robot.camera.height_px = 480;
  d.robot.joints_deg = {{"pan", 0.0}};
  return d;
}

/// Every message type between a listening agent and a client-only console, over TCP only.
void exchangeEveryType(Node& agent, Node& console, const std::string& robot_id) {
  const VideoFrame frame = bigFrame(120 * 1024, 42);
  const VideoFrame got_frame = roundTrip(agent, console, frame);
  EXPECT_EQ(got_frame.frame_id, frame.frame_id);
  EXPECT_EQ(got_frame.data, frame.data);
  EXPECT_EQ(got_frame.joints_deg, frame.joints_deg);
  EXPECT_DOUBLE_EQ(got_frame.odom_pose.y_m, frame.odom_pose.y_m);

  const RobotAnnouncement a{robot_id, "Webot", "webot", {"click_goal", "joystick"}};
  EXPECT_EQ(roundTrip(agent, console, a).capabilities, a.capabilities);
  const RobotDescription d = description(robot_id);
  const RobotDescription got_d = roundTrip(agent, console, d);
  EXPECT_EQ(got_d.robot.name, "webot");
  EXPECT_EQ(got_d.robot.footprint_m.size(), 4u);
  EXPECT_EQ(got_d.robot.camera.camera_name, "webot_camera");
  const Odometry o{12.5, {3.0, -4.0, 1.25}, 0.3, -0.1};
  EXPECT_DOUBLE_EQ(roundTrip(agent, console, o).pose.y_m, -4.0);

  Scan s;  // the largest scan the contract allows: 10,000 beams, ~80 KB
  s.stamp_s = 9.75;
  for (int i = 0; i < 10000; ++i) {
    s.angles_rad.push_back(static_cast<float>(i) * 0.000628f);
    s.ranges_m.push_back(0.5f + 0.0001f * static_cast<float>(i));
  }
  const Scan got_s = roundTrip(agent, console, s);
  EXPECT_EQ(got_s.angles_rad, s.angles_rad);
  EXPECT_EQ(got_s.ranges_m, s.ranges_m);

  NavStatus n;
  n.stamp_s = 7.5;
  n.goal_id = 3;
  n.state = core::NavState::navigating;
  n.controller_id = "op1@desk";
  const NavStatus got_n = roundTrip(agent, console, n);
  EXPECT_EQ(got_n.state, n.state);
  EXPECT_EQ(got_n.controller_id, n.controller_id);
  Path p;
  p.goal_id = 3;
  for (int i = 0; i < 2000; ++i) {
    p.poses.push_back({0.01 * i, -0.02 * i, 0.001 * i});
  }
  EXPECT_EQ(roundTrip(agent, console, p).poses.size(), p.poses.size());

  const CmdVelocity v{10.25, 77, 0.35, -0.5, true};
  const CmdVelocity got_v = roundTrip(console, agent, v);
  EXPECT_EQ(got_v.seq, v.seq);
  EXPECT_DOUBLE_EQ(got_v.w_radps, v.w_radps);
  EXPECT_TRUE(got_v.deadman);
  const CmdGoal g{11.5, 5, 1234, 320.25, 400.75, true, -1.5};
  EXPECT_DOUBLE_EQ(roundTrip(console, agent, g).v_px, g.v_px);
  CmdControl c;
  c.seq = 4;
  c.command = CmdControl::Command::take_control;
  EXPECT_EQ(roundTrip(console, agent, c).command, c.command);
  const Heartbeat h{"console-1", 100, 1000.5, 99, 999.25, 999.75};
  EXPECT_EQ(roundTrip(console, agent, h).sender_id, h.sender_id);
  const Heartbeat back{"agent", 5, 1.0, 100, 1000.5, 1000.6};
  EXPECT_EQ(roundTrip(agent, console, back).echo_seq, back.echo_seq);
}

TEST(TcpLink, ListenerAndClientExchangeEveryMessageType) {
  test::Wan wan;
  const std::string id = testRobotId();
  Node agent(wan.listener(4, id, "agent"));
  const auto t0 = std::chrono::steady_clock::now();
  Node console(wan.client(4, id, "console"));
  {  // time for a client to connect and get its first sample
    Mailbox<Odometry> box;
    auto reader = console.createReader<Odometry>(box.callbacks());
    auto writer = agent.createWriter<Odometry>();
    ASSERT_TRUE(writeUntilReceived(*writer, Odometry{1.0, {}, 0.0, 0.0}, box, 10.0));
    std::printf(
        "[figure] tcp (25 ms each way): first sample %.3f s after the client node "
        "was made\n",
        since(t0));
  }
  EXPECT_GE(establishedOn(wan.listen_port), 1) << "no TCP connection to the listening port";
  exchangeEveryType(agent, console, id);
}

TEST(TcpLink, VideoStreamArrivesWholeAndInOrder) {
  test::Wan wan;
  const std::string id = testRobotId();
  Node agent(wan.listener(5, id, "agent"));
  Node console(wan.client(5, id, "console"));
  std::mutex mutex;
  std::vector<std::uint64_t> ids;
  std::vector<double> latencies_s;
  std::size_t bad = 0;
  const VideoFrame frame = bigFrame(100 * 1024, 1);
  ReaderCallbacks<VideoFrame> cb;
  cb.on_data = [&](const VideoFrame& f) {
    std::lock_guard<std::mutex> lock(mutex);
    ids.push_back(f.frame_id);
    latencies_s.push_back(wireNow_s() - f.stamp_s);
    bad += f.data.size() != frame.data.size() ||
           !std::equal(f.data.begin() + 8, f.data.end(), frame.data.begin() + 8);
  };
  auto reader = console.createReader<VideoFrame>(cb);
  auto writer = agent.createWriter<VideoFrame>();
  ASSERT_TRUE(waitUntil(
      [&] { return writer->matchedReaders() > 0 && reader->matchedWriters() > 0; }, 10.0));
  // 30 fps for 2 s, 100 KB frames (~3 MB/s): TCP loses nothing on loopback.
  VideoFrame f = frame;
  const int n = 60;
  for (int i = 1; i <= n; ++i) {
    f.frame_id = static_cast<std::uint64_t>(i);
    f.stamp_s = wireNow_s();
    EXPECT_TRUE(writer->write(f));
    std::this_thread::sleep_for(std::chrono::milliseconds(33));
  }
  waitUntil(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return !ids.empty() && ids.back() == static_cast<std::uint64_t>(n);
      },
      3.0);
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(bad, 0u);
  EXPECT_TRUE(std::is_sorted(ids.begin(), ids.end()));  // best effort, keep last 1: no repeats
  std::string missing;
  for (int i = 1, k = 0; i <= n; ++i) {
    if (k < static_cast<int>(ids.size()) && ids[k] == static_cast<std::uint64_t>(i)) {
      ++k;
    } else {
      missing += " " + std::to_string(i);
    }
  }
  EXPECT_GE(ids.size(), static_cast<std::size_t>(n - 1)) << "missing:" << missing;
  std::sort(latencies_s.begin(), latencies_s.end());
  if (!latencies_s.empty()) {
    std::printf(
        "[figure] tcp video 100 KB x 30 fps, 25 ms each way: %zu/%d frames, latency "
        "median %.2f ms, max %.2f ms\n",
        ids.size(), n, 1e3 * latencies_s[latencies_s.size() / 2], 1e3 * latencies_s.back());
  }
}

TEST(TcpLink, TwoClientNodesOfOneProcessBothGetTheirData) {
  // The console has two nodes (discovery and robot) that both connect to the robot.
  test::Wan wan;
  const std::string id = testRobotId();
  Node agent(wan.listener(6, id, "agent"));
  Node discovery(wan.client(6, "", "console-discovery"));
  Node robot(wan.client(6, id, "console"));
  Mailbox<RobotAnnouncement> robots;
  Mailbox<Odometry> odometry;
  auto robots_reader = discovery.createReader<RobotAnnouncement>(robots.callbacks());
  auto odometry_reader = robot.createReader<Odometry>(odometry.callbacks());
  auto announcer = agent.createWriter<RobotAnnouncement>();
  auto odometry_writer = agent.createWriter<Odometry>();
  ASSERT_TRUE(announcer->write(RobotAnnouncement{id, "Webot", "webot", {}}));
  EXPECT_TRUE(waitUntil([&] { return robots.count() == 1; }, 10.0));
  EXPECT_TRUE(
      writeUntilReceived(*odometry_writer, Odometry{2.0, {1.0, 2.0, 3.0}, 0, 0}, odometry, 10.0));
  Mailbox<CmdVelocity> commands;
  auto command_reader = agent.createReader<CmdVelocity>(commands.callbacks());
  auto command_writer = robot.createWriter<CmdVelocity>();
  EXPECT_TRUE(
      writeUntilReceived(*command_writer, CmdVelocity{1.0, 1, 0.1, 0.0, true}, commands, 10.0));
}

TEST(TcpLink, CommandsAt20HzStartOverA50msRoundTrip) {
  // The first sample of a new stream over TCP is lost (its logical port is opened on the
  // way); a keep-last-1 reliable reader with room for one sample then never got past the
  // gap while the writer wrote faster than the round trip (qos.cpp).
  test::Wan wan;
  const std::string id = testRobotId();
  Node agent(wan.listener(10, id, "agent"));
  Node console(wan.client(10, id, "console"));
  Mailbox<CmdVelocity> commands;
  auto reader = agent.createReader<CmdVelocity>(commands.callbacks());
  auto writer = console.createWriter<CmdVelocity>();
  ASSERT_TRUE(waitUntil(
      [&] { return writer->matchedReaders() > 0 && reader->matchedWriters() > 0; }, 10.0));
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t k = 1; k <= 60 && commands.count() < 10; ++k) {  // 3 s at 20 Hz
    writer->write(CmdVelocity{wireNow_s(), k, 0.2, 0.0, true});
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_GE(commands.count(), 10u) << "cmd_velocity at 20 Hz did not get through";
  std::printf("[figure] tcp (25 ms each way): cmd_velocity at 20 Hz, 10 samples in %.3f s\n",
              since(t0));
}

TEST(TcpLink, AClientStartedBeforeItsListenerConnectsWhenItComes) {
  // Direct (no relay): a client that finds nobody listening takes a race-free path when it
  // dials again.
  const int port = freeTcpPort();
  const std::string id = testRobotId();
  Node console(tcpOptions(7, id, "console", 0, {loopbackAt(port)}));
  Mailbox<Odometry> box;
  auto reader = console.createReader<Odometry>(box.callbacks());
  std::this_thread::sleep_for(std::chrono::seconds(1));  // connecting to nobody meanwhile
  const auto t0 = std::chrono::steady_clock::now();
  Node agent(tcpOptions(7, id, "agent", port));
  auto writer = agent.createWriter<Odometry>();
  ASSERT_TRUE(writeUntilReceived(*writer, Odometry{3.0, {}, 0, 0}, box, 20.0));
  std::printf(
      "[figure] tcp client up before its listener: first sample %.3f s after the "
      "listener started\n",
      since(t0));
}

TEST(TcpLink, AListenPortInUseIsRefusedNamingTheKey) {
  const int port = freeTcpPort();
  Node first(tcpOptions(8, "r1", "first", port));
  try {
    Node second(tcpOptions(8, "r1", "second", port));
    FAIL() << "a second node listened on the same port";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("link.tcp.listen_port"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::to_string(port)), std::string::npos) << e.what();
  }
}

TEST(TcpLink, AnUdpNodeAndATcpNodeDoNotMeet) {
  const int port = freeTcpPort();
  const std::string id = testRobotId();
  Node lan(test::loopbackOptions(9, id, "lan"));
  Node agent(tcpOptions(9, id, "agent", port));
  Mailbox<Odometry> box;
  auto reader = lan.createReader<Odometry>(box.callbacks());
  auto writer = agent.createWriter<Odometry>();
  EXPECT_FALSE(waitUntil([&] { return writer->matchedReaders() > 0; }, 2.0));
}

// --- TLS -------------------------------------------------------------------------------

class TlsLink : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::haveOpenssl()) {
      GTEST_SKIP() << "openssl not installed: cannot make test certificates";
    }
    robot_ = test::makeTlsFiles(dir_.path(), "ca", "robot");
    console_ = test::makeTlsFiles(dir_.path(), "ca", "console");
    foreign_ = test::makeTlsFiles(dir_.path(), "other_ca", "intruder");
    ASSERT_FALSE(robot_.cert_file.empty() || console_.cert_file.empty() ||
                 foreign_.cert_file.empty())
        << "openssl failed in " << dir_.path();
  }
  NodeOptions agentOptions(int offset) const {
    auto o = wan_.listener(offset, testRobotId(), "agent");
    o.link.tls = test::tlsWith(robot_);
    return o;
  }
  NodeOptions consoleOptions(int offset, const test::TlsFiles& files, bool certificate = true,
                             bool verify = true) const {
    auto o = wan_.client(offset, testRobotId(), "console");
    o.link.tls = test::tlsWith(files, certificate, verify);
    return o;
  }
  test_support::TempDir dir_{"clickgo_tls"};
  test::TlsFiles robot_;
  test::TlsFiles console_;
  test::TlsFiles foreign_;
  test::Wan wan_;
};

TEST_F(TlsLink, APairTalksOverTls) {
  Node agent(agentOptions(16));
  const auto t0 = std::chrono::steady_clock::now();
  Node console(consoleOptions(16, console_));
  Mailbox<VideoFrame> box;
  auto reader = console.createReader<VideoFrame>(box.callbacks());
  auto writer = agent.createWriter<VideoFrame>();
  const VideoFrame f = bigFrame(110 * 1024, 9);
  ASSERT_TRUE(writeUntilReceived(*writer, f, box, 10.0));
  std::printf(
      "[figure] tls (25 ms each way): first 110 KB frame %.3f s after the client node "
      "was made\n",
      since(t0));
  EXPECT_EQ(box.samples().front().data, f.data);
  Mailbox<CmdVelocity> commands;
  auto command_reader = agent.createReader<CmdVelocity>(commands.callbacks());
  auto command_writer = console.createWriter<CmdVelocity>();
  EXPECT_TRUE(
      writeUntilReceived(*command_writer, CmdVelocity{1.0, 1, 0.2, 0.1, true}, commands, 10.0));
}

TEST_F(TlsLink, AClientTrustingAnotherCaGetsNothing) {
  Node agent(agentOptions(17));
  Node intruder(consoleOptions(17, foreign_));
  Mailbox<Odometry> box;
  auto reader = intruder.createReader<Odometry>(box.callbacks());
  auto writer = agent.createWriter<Odometry>();
  EXPECT_FALSE(writeUntilReceived(*writer, Odometry{1.0, {}, 0, 0}, box, 4.0));
  EXPECT_EQ(writer->matchedReaders(), 0);
}

TEST_F(TlsLink, APlainTcpClientGetsNothing) {
  Node agent(agentOptions(18));
  Node plain(wan_.client(18, testRobotId(), "plain"));
  Mailbox<Odometry> box;
  auto reader = plain.createReader<Odometry>(box.callbacks());
  auto writer = agent.createWriter<Odometry>();
  EXPECT_FALSE(writeUntilReceived(*writer, Odometry{1.0, {}, 0, 0}, box, 4.0));
}

TEST_F(TlsLink, TheListenerDoesNotCheckClientCertificates) {
  // Fast DDS 2.9.1 never asks a connecting node for its certificate (link_profile.hpp): a
  // client that checks nothing, with a certificate of another CA or none, is served. If this
  // test fails, a Fast DDS update closed the gap: update link_profile.hpp.
  Node agent(agentOptions(19));
  Node careless(consoleOptions(19, foreign_, /*certificate=*/true, /*verify=*/false));
  Mailbox<Odometry> box;
  auto reader = careless.createReader<Odometry>(box.callbacks());
  auto writer = agent.createWriter<Odometry>();
  EXPECT_TRUE(writeUntilReceived(*writer, Odometry{1.0, {}, 0, 0}, box, 10.0));
}

// --- DDS Security on top of TCP and TLS --------------------------------------------------

TEST_F(TlsLink, DdsSecurityWorksOnTopOfTcpAndTls) {
  const std::string certs = dir_.path() + "/dds";
  const std::string script = std::string(CLICKGO_SOURCE_DIR) + "/scripts/dds-certs.sh";
  ASSERT_TRUE(test::run(script + " " + certs + " agent:" + testRobotId() +
                        " console:op1=" + testRobotId()));
  auto agent_options = agentOptions(32);
  agent_options.security_dir = certs + "/" + testRobotId();
  auto console_options = consoleOptions(32, console_);
  console_options.security_dir = certs + "/op1";
  Node agent(agent_options);
  Node console(console_options);
  // A TLS client of the right CA without DDS Security: the link is up, DDS keeps it out.
  Node unsecured(consoleOptions(32, console_));

  Mailbox<VideoFrame> video;
  Mailbox<VideoFrame> stolen;
  auto video_reader = console.createReader<VideoFrame>(video.callbacks());
  auto stolen_reader = unsecured.createReader<VideoFrame>(stolen.callbacks());
  auto video_writer = agent.createWriter<VideoFrame>();
  const VideoFrame f = bigFrame(100 * 1024, 5);
  ASSERT_TRUE(writeUntilReceived(*video_writer, f, video, 15.0));
  EXPECT_EQ(video.samples().front().data, f.data);
  Mailbox<CmdVelocity> commands;
  auto command_reader = agent.createReader<CmdVelocity>(commands.callbacks());
  auto command_writer = console.createWriter<CmdVelocity>();
  EXPECT_TRUE(
      writeUntilReceived(*command_writer, CmdVelocity{1.0, 1, 0.2, 0.0, true}, commands, 10.0));
  auto forged = unsecured.createWriter<CmdVelocity>();
  for (int i = 0; i < 20; ++i) {
    forged->write(CmdVelocity{1.0, 100u + static_cast<std::uint64_t>(i), 1.0, 0.0, true});
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  for (const auto& c : commands.samples()) {
    EXPECT_LT(c.seq, 100u) << "a command of the unsecured node reached the agent";
  }
  EXPECT_EQ(stolen.count(), 0u);
}

}  // namespace
}  // namespace clickgo::transport
