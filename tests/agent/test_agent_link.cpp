// The agent over an internet link profile: the in-process service (real simulator) listening
// on TCP (--link), a console made of transport nodes that only connects out to it. The console
// sees the announcement and the video, takes control, drives with the joystick stream, and
// the robot stops when the stream stops, when the console goes, and when the link dies (a
// relay standing for the internet stops forwarding).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "../transport/tcp_relay.hpp"
#include "agent_test_util.hpp"
#include "clickgo/service/agent_service.hpp"
#include "clickgo/transport/node.hpp"

namespace clickgo::service {
namespace {

using transport::CmdControl;

int freeTcpPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  ::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

/// Writes a tcp link profile listening on port (announcing public_port when not 0).
std::string writeProfile(int port, int public_port) {
  const std::string path = "/tmp/clickgo_agent_tcp_" + std::to_string(getpid()) + ".yaml";
  std::ofstream f(path);
  f << "link:\n  transport: tcp\n  tcp:\n    listen_port: " << port << "\n";
  if (public_port != 0) {
    f << "    wan_port: " << public_port << "\n";
  }
  return path;
}

/// A console that only connects out, over TCP, to 127.0.0.1:port.
class TcpConsole {
 public:
  TcpConsole(int domain, const std::string& robot_id, int port) {
    transport::NodeOptions n;
    n.domain_id = domain;
    n.robot_id = robot_id;
    n.participant_name = "tcp-console";
    n.loopback_only = true;
    n.lease_duration_s = 1.0;
    n.link.transport = transport::LinkTransport::tcp;
    n.link.tcp.peers = {transport::LinkEndpoint{"127.0.0.1", port}};
    node_ = std::make_unique<transport::Node>(n);
    transport::ReaderCallbacks<transport::RobotAnnouncement> rcb;
    rcb.on_data = [this](const transport::RobotAnnouncement&) { ++announcements_; };
    robots_ = node_->createReader<transport::RobotAnnouncement>(rcb);
    transport::ReaderCallbacks<transport::VideoFrame> vcb;
    vcb.on_data = [this](const transport::VideoFrame& f) {
      if (!f.data.empty()) {
        ++frames_;
      }
    };
    video_ = node_->createReader<transport::VideoFrame>(vcb);
    transport::ReaderCallbacks<transport::NavStatus> scb;
    scb.on_data = [this](const transport::NavStatus& s) {
      std::lock_guard<std::mutex> lock(mutex_);
      controller_ = s.controller_participant;
    };
    status_ = node_->createReader<transport::NavStatus>(scb);
    heartbeat_w_ = node_->createWriter<transport::Heartbeat>();
    control_w_ = node_->createWriter<transport::CmdControl>();
    velocity_w_ = node_->createWriter<transport::CmdVelocity>();
    thread_ = std::thread([this] { loop(); });
  }
  ~TcpConsole() {
    running_ = false;
    thread_.join();
    robots_.reset();
    video_.reset();
    status_.reset();
  }

  int announcements() const { return announcements_.load(); }
  int frames() const { return frames_.load(); }
  bool inControl() {
    std::lock_guard<std::mutex> lock(mutex_);
    return controller_ == node_->participantId();
  }
  void takeControl() {
    CmdControl c;
    c.stamp_s = transport::wireNow_s();
    c.seq = ++control_seq_;
    c.command = CmdControl::Command::take_control;
    control_w_->write(c);
  }
  void joystick(double v_mps) { joystick_v_ = v_mps; }

 private:
  /// Heartbeats at 10 Hz, the joystick stream at 20 Hz while joystick_v_ is not zero.
  void loop() {
    std::uint64_t hb = 0, vel = 0;
    auto next = std::chrono::steady_clock::now();
    for (int tick = 0; running_; ++tick) {
      if (tick % 2 == 0) {
        transport::Heartbeat h;
        h.sender_id = "tcp-console";
        h.seq = ++hb;
        h.send_stamp_s = transport::wireNow_s();
        heartbeat_w_->write(h);
      }
      const double v = joystick_v_;
      if (v != 0.0) {
        velocity_w_->write(transport::CmdVelocity{transport::wireNow_s(), ++vel, v, 0.0, true});
      }
      next += std::chrono::milliseconds(50);
      std::this_thread::sleep_until(next);
    }
  }

  std::unique_ptr<transport::Node> node_;
  std::unique_ptr<transport::Reader<transport::RobotAnnouncement>> robots_;
  std::unique_ptr<transport::Reader<transport::VideoFrame>> video_;
  std::unique_ptr<transport::Reader<transport::NavStatus>> status_;
  std::unique_ptr<transport::Writer<transport::Heartbeat>> heartbeat_w_;
  std::unique_ptr<transport::Writer<transport::CmdControl>> control_w_;
  std::unique_ptr<transport::Writer<transport::CmdVelocity>> velocity_w_;
  std::atomic<int> announcements_{0};
  std::atomic<int> frames_{0};
  std::atomic<double> joystick_v_{0.0};
  std::atomic<bool> running_{true};
  std::uint64_t control_seq_ = 0;
  std::mutex mutex_;
  std::string controller_;
  std::thread thread_;
};

TEST(AgentLink, AConsoleBehindNatDrivesTheAgentOverTcp) {
  const int port = freeTcpPort();
  const std::string profile = writeProfile(port, 0);
  AgentOptions o = test::agentOptions();
  o.link_file = profile;
  o.log_json = true;
  // The console first: a client that finds nobody listening dials again later, which avoids
  // Fast DDS 2.9.1's handshake race on loopback (link_profile.hpp).
  auto console = std::make_unique<TcpConsole>(o.domain_id, o.robot_id, port);
  std::ostringstream log;
  const double t0 = test::steadyNow();
  AgentService agent(o, log);  // listens 1.5 s for another agent of its id first
  agent.start();
  std::remove(profile.c_str());
  ASSERT_GE(test::waitUntil([&] { return console->announcements() > 0; }, 30.0), 0.0)
      << "no announcement over TCP\n"
      << log.str();
  ASSERT_GE(test::waitUntil([&] { return console->frames() > 0; }, 10.0), 0.0) << "no video";
  const double first_frame_s = test::steadyNow() - t0;
  const int frames0 = console->frames();
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const double fps = (console->frames() - frames0) / 2.0;
  ASSERT_GE(test::waitUntil(
                [&] {
                  console->takeControl();
                  return console->inControl() && agent.snapshot().link == "up";
                },
                10.0, 0.2),
            0.0)
      << "control not granted over TCP\n"
      << log.str();
  const double x0 = agent.snapshot().true_pose.x_m;
  console->joystick(0.3);
  ASSERT_GE(test::waitUntil([&] { return agent.snapshot().true_pose.x_m > x0 + 0.2; }, 10.0), 0.0)
      << "the joystick stream did not drive the robot";
  EXPECT_EQ(agent.snapshot().mode, "joystick");
  console->joystick(0.0);
  const double released =
      test::waitUntil([&] { return agent.snapshot().commanded_v_mps == 0.0; }, 2.0, 0.001);
  EXPECT_GE(released, 0.0);
  console->joystick(0.3);
  ASSERT_GE(test::waitUntil([&] { return agent.snapshot().commanded_v_mps > 0.2; }, 5.0), 0.0);
  console.reset();  // the console goes while driving
  const double gone =
      test::waitUntil([&] { return agent.snapshot().commanded_v_mps == 0.0; }, 3.0, 0.001);
  EXPECT_GE(gone, 0.0) << log.str();
  EXPECT_LT(gone, 0.5);
  std::printf(
      "[figure] agent over tcp: first frame %.2f s after the agent was made, %.1f fps, joystick "
      "released -> zero %.3f s, console gone while driving -> zero %.3f s\n",
      first_frame_s, fps, released, gone);
  agent.stop();
}

TEST(AgentLink, TheRobotStopsWhenTheTcpLinkDiesWhileDriving) {
  const int port = freeTcpPort();
  transport::test::TcpRelay relay(port);  // 25 ms each way, then a dead link
  const std::string profile = writeProfile(port, relay.port());
  AgentOptions o = test::agentOptions();
  o.link_file = profile;
  o.log_json = true;
  std::ostringstream log;
  AgentService agent(o, log);
  agent.start();
  std::remove(profile.c_str());
  TcpConsole console(o.domain_id, o.robot_id, relay.port());
  ASSERT_GE(test::waitUntil([&] { return console.frames() > 0; }, 30.0), 0.0) << log.str();
  ASSERT_GE(test::waitUntil(
                [&] {
                  console.takeControl();
                  return console.inControl() && agent.snapshot().link == "up";
                },
                10.0, 0.2),
            0.0)
      << log.str();
  console.joystick(0.3);
  ASSERT_GE(test::waitUntil([&] { return agent.snapshot().commanded_v_mps > 0.2; }, 10.0), 0.0);
  const double t0 = test::steadyNow();
  relay.freeze(true);
  const double stopped =
      test::waitUntil([&] { return agent.snapshot().commanded_v_mps == 0.0; }, 3.0, 0.001);
  const double lost = test::waitUntil([&] { return agent.snapshot().link == "lost"; }, 3.0);
  const double lost_s = lost >= 0.0 ? test::steadyNow() - t0 : -1.0;
  std::printf(
      "[figure] agent over tcp, link dead while driving: command zero %.3f s and link "
      "lost by %.3f s after the link died\n",
      stopped, lost_s);
  EXPECT_GE(stopped, 0.0) << log.str();
  EXPECT_LT(stopped, 0.6);  // PROTOCOL.md: link lost => command zero within 0.5 s
  EXPECT_GE(lost, 0.0);
  relay.freeze(false);
  agent.stop();
}

}  // namespace
}  // namespace clickgo::service
