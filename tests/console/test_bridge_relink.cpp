// The bridge makes its robot node again when the robot goes silent on a TCP link that only
// connects out (a console behind NAT): Fast DDS 2.9.1 keeps a node deaf after its
// connection was reset. Real Fast DDS participants over TCP on loopback, a private domain.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <QCoreApplication>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "../transport/tcp_relay.hpp"
#include "clickgo/console/dds_bridge.hpp"
#include "clickgo/transport/node.hpp"

using namespace clickgo;
using namespace clickgo::console;

namespace {

/// Domains 10..19 belong to this test.
int privateDomain() {
  return 10 + static_cast<int>(::getpid() % 10);
}

/// A TCP port of 127.0.0.1 free now (the system's pick).
int freeTcpPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  int port = -1;
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0) {
    socklen_t len = sizeof a;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
  }
  ::close(fd);
  return port;
}

bool spinUntil(const std::function<bool()>& pred, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    if (pred()) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return pred();
}

/// The robot: listens on TCP (announcing the relay's port, as behind a port forward),
/// announces itself and answers the console's heartbeats while `answering`.
struct TcpRobot {
  transport::Node node;
  std::unique_ptr<transport::Writer<transport::RobotAnnouncement>> announce;
  std::unique_ptr<transport::Writer<transport::Heartbeat>> hb_out;
  std::unique_ptr<transport::Reader<transport::Heartbeat>> hb_in;
  std::atomic<bool> answering{true};
  std::atomic<std::uint64_t> seq{0};

  TcpRobot(int domain, int port, int announced_port)
      : node([&] {
          transport::NodeOptions o;
          o.domain_id = domain;
          o.robot_id = "relinkbot";
          o.participant_name = "relinkbot";
          o.loopback_only = true;
          o.link.transport = transport::LinkTransport::tcp;
          o.link.tcp.listen_port = port;
          o.link.tcp.wan_port = announced_port;
          return o;
        }()) {
    announce = node.createWriter<transport::RobotAnnouncement>();
    hb_out = node.createWriter<transport::Heartbeat>();
    transport::ReaderCallbacks<transport::Heartbeat> cb;
    const std::string self = node.participantId();
    cb.on_sample = [this, self](const transport::Heartbeat& m, const transport::Sender& s) {
      if (s.participant == self || !answering.load()) {
        return;
      }
      transport::Heartbeat echo;
      echo.sender_id = "relinkbot";
      echo.seq = ++seq;
      echo.send_stamp_s = transport::wireNow_s();
      echo.echo_seq = m.seq;
      echo.echo_send_stamp_s = m.send_stamp_s;
      echo.echo_receive_stamp_s = echo.send_stamp_s;
      hb_out->write(echo);
    };
    hb_in = node.createReader<transport::Heartbeat>(std::move(cb));
  }
  void announceNow() {
    transport::RobotAnnouncement a;
    a.robot_id = "relinkbot";
    a.name = "relinkbot";
    announce->write(a);
  }
};

}  // namespace

class BridgeRelink : public ::testing::Test {
 protected:
  BridgeRelink() : port_(freeTcpPort()), relay_(port_), robot_(domain_, port_, relay_.port()) {
    BridgeOptions o;
    o.domain_id = domain_;
    o.robot_id = "relinkbot";
    o.loopback_only = true;
    o.link.transport = transport::LinkTransport::tcp;
    o.link.tcp.peers = {{"127.0.0.1", relay_.port()}};
    o.relink_after_s = 1.0;
    o.relink_period_s = 2.0;
    threaded_ = std::make_unique<DdsBridge::Threaded>(o);
    DdsBridge* bridge = threaded_->bridge();
    QObject::connect(bridge, &DdsBridge::ownParticipant, [this](const QString&, const QString& p) {
      std::lock_guard<std::mutex> lock(m_);
      participants_.push_back(p);
    });
    QObject::connect(bridge, &DdsBridge::error, [this](const QString& e) {
      std::lock_guard<std::mutex> lock(m_);
      relinks_ += e.contains("connecting to it again") ? 1 : 0;
    });
    QObject::connect(bridge, &DdsBridge::heartbeat,
                     [this](bool, double, double) { ++heartbeats_; });
    threaded_->start();
    announcer_ = std::thread([this] {
      while (!stop_.load()) {
        robot_.announceNow();
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    });
  }
  ~BridgeRelink() override {
    stop_ = true;
    announcer_.join();
    threaded_->stop();
  }
  bool heardAgain(double timeout_s) {
    const int before = heartbeats_.load();
    return spinUntil([&] { return heartbeats_.load() > before + 5; }, timeout_s);
  }
  int relinks() {
    std::lock_guard<std::mutex> lock(m_);
    return relinks_;
  }
  std::size_t participants() {
    std::lock_guard<std::mutex> lock(m_);
    return participants_.size();
  }

  const int domain_ = privateDomain();
  int port_;
  transport::test::TcpRelay relay_;  ///< 25 ms each way: the link to the robot
  TcpRobot robot_;
  std::unique_ptr<DdsBridge::Threaded> threaded_;
  std::mutex m_;
  std::vector<QString> participants_;
  int relinks_ = 0;
  std::atomic<int> heartbeats_{0};
  std::atomic<bool> stop_{false};
  std::thread announcer_;
};

TEST_F(BridgeRelink, ASilentRobotGetsANewNodeAndIsHeardAgain) {
  ASSERT_TRUE(heardAgain(30.0)) << "the link did not come up";
  EXPECT_EQ(relinks(), 0);
  robot_.answering = false;  // silent: the bridge makes a new node (a new participant)
  EXPECT_TRUE(spinUntil([&] { return relinks() >= 1 && participants() >= 2; }, 20.0));
  robot_.answering = true;
  EXPECT_TRUE(heardAgain(30.0)) << "the new node does not hear the robot";
}

// A reset connection (a NAT that forgot the flow, an address change): Fast DDS 2.9.1 leaves
// the old node deaf, the new one hears the robot.
TEST_F(BridgeRelink, AResetConnectionIsHeardAgainByItself) {
  ASSERT_TRUE(heardAgain(30.0)) << "the link did not come up";
  relay_.cut();
  EXPECT_TRUE(heardAgain(30.0)) << "not heard again after a reset; relinks: " << relinks();
  std::printf("[figures] relinks after a reset: %d\n", relinks());
}
