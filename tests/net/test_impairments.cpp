// The impairments of ImpairedNetwork measured: delay (per direction, jitter in order), loss,
// bandwidth caps, outages. Bounds are wide enough for a loaded 2-core machine and tight
// enough to fail when a piece is missing (no delayer: ~0 ms; no loss rule: 0 lost; no tbf:
// hundreds of Mbit/s).

#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>

#include "net_fixture.hpp"
#include "net_probe.hpp"

namespace clickgo::test {
namespace {

using Net = ImpairedNetwork;
using std::chrono::milliseconds;

constexpr uint16_t kPort = 7400;

bool sameEndpoint(const sockaddr_in& a, const sockaddr_in& b) {
  return a.sin_addr.s_addr == b.sin_addr.s_addr && a.sin_port == b.sin_port;
}

/// A rendezvous relay in the server: the robot registers ("REG"), then what the console sends
/// goes to the robot and what the robot sends goes to the console. With an echo at the robot
/// this is the console<->robot path of the real system, through both NATs.
class Relay {
 public:
  explicit Relay(const Net& net)
      : loop_(udpSocket(net, Host::server, kPort),
              [this](int fd, const std::string& data, const sockaddr_in& from) {
                std::lock_guard<std::mutex> lock(mutex_);
                if (data == "REG") {
                  robot_ = from;
                  registered_ = true;
                } else if (registered_ && sameEndpoint(from, robot_)) {
                  sendto(fd, data.data(), data.size(), 0,
                         reinterpret_cast<const sockaddr*>(&console_), sizeof console_);
                } else if (registered_) {
                  console_ = from;
                  sendto(fd, data.data(), data.size(), 0,
                         reinterpret_cast<const sockaddr*>(&robot_), sizeof robot_);
                }
              }) {}
  bool registered() {
    std::lock_guard<std::mutex> lock(mutex_);
    return registered_;
  }

 private:
  std::mutex mutex_;
  sockaddr_in robot_{};
  sockaddr_in console_{};
  bool registered_ = false;
  UdpLoop loop_;  // last: stopped first
};

/// Registers the robot's socket with the relay (retried: REG may be lost).
bool registerRobot(Relay& relay, int robot_fd) {
  const sockaddr_in to = addressOf(Net::kServerAddress, kPort);
  for (int i = 0; i < 20 && !relay.registered(); ++i) {
    sendto(robot_fd, "REG", 3, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    std::this_thread::sleep_for(milliseconds(150));
  }
  return relay.registered();
}

/// Collects the seqs of the probes that arrive, in arrival order, with their one-way delays.
class Sink {
 public:
  Sink(const Net& net, Host host, uint16_t port)
      : loop_(udpSocket(net, host, port), [this](int, const std::string& data, const sockaddr_in&) {
          Probe probe;
          if (parseProbe(data, &probe)) {
            std::lock_guard<std::mutex> lock(mutex_);
            seqs_.push_back(probe.seq);
            one_way_ms_.push_back(static_cast<double>(monotonicNs() - probe.sent_ns) / 1e6);
          }
        }) {}
  int fd() const { return loop_.fd(); }
  std::vector<uint32_t> seqs() {
    std::lock_guard<std::mutex> lock(mutex_);
    return seqs_;
  }
  std::vector<double> oneWayMs() {
    std::lock_guard<std::mutex> lock(mutex_);
    return one_way_ms_;
  }

 private:
  std::mutex mutex_;
  std::vector<uint32_t> seqs_;
  std::vector<double> one_way_ms_;
  UdpLoop loop_;
};

/// Sends count probes over duration_ms in small bursts (a sleep per datagram would not keep
/// the pace on a loaded machine); waits for the stragglers.
void sendProbes(int fd, const sockaddr_in& to, int count, double duration_ms) {
  const int64_t start = monotonicNs();
  for (int i = 0; i < count; ++i) {
    const auto due = start + static_cast<int64_t>(duration_ms * 1e6 * i / count);
    while (monotonicNs() < due) {
      std::this_thread::sleep_for(milliseconds(1));
    }
    Probe probe;
    probe.seq = static_cast<uint32_t>(i);
    probe.sent_ns = monotonicNs();
    sendProbe(fd, to, probe);
  }
  std::this_thread::sleep_for(milliseconds(500));
}

double lostPct(const std::vector<uint32_t>& seqs, int count) {
  std::vector<bool> seen(static_cast<size_t>(count), false);
  int unique = 0;
  for (uint32_t s : seqs) {
    if (s < seen.size() && !seen[s]) {
      seen[s] = true;
      ++unique;
    }
  }
  return 100.0 * (count - unique) / count;
}

TEST_F(NetTest, ConsoleToRobotRoundTripIs150msAndZeroWithoutDelay) {
  Net net;  // the default profile
  Relay relay(net);
  UdpLoop robot(udpSocket(net, Host::robot), probeEcho());
  ASSERT_TRUE(registerRobot(relay, robot.fd()));
  Fd console = udpSocket(net, Host::console);
  const sockaddr_in to = addressOf(Net::kServerAddress, kPort);
  std::vector<double> back_ms;
  const auto rtt = probeRoundTrips(console.get(), to, 40, 20, 700, &back_ms);
  ASSERT_GE(rtt.size(), 30u);  // ~4 % lost on the whole round trip
  const double p50 = median(rtt);
  std::printf(
      "console<->robot via the relay: round trip p50 %.1f ms (robot->console %.1f ms), "
      "%zu/40 came back\n",
      p50, median(back_ms), rtt.size());
  EXPECT_GE(p50, 140.0);
  EXPECT_LE(p50, 260.0);
  EXPECT_GE(median(back_ms), 70.0);  // half of it on the way back
  EXPECT_LE(median(back_ms), 130.0);

  // One side's share: console<->server, by ping (a program spawned in the namespace).
  const auto ping = pingMs(net, Host::console, Net::kServerAddress, 10, 0.05);
  ASSERT_GE(ping.size(), 7u);
  std::printf("console<->server ping p50 %.1f ms\n", median(ping));
  EXPECT_GE(median(ping), 70.0);
  EXPECT_LE(median(ping), 130.0);

  net.configure(ImpairedNetworkOptions::clean());
  const auto fast = probeRoundTrips(console.get(), to, 20, 10, 200);
  ASSERT_GE(fast.size(), 19u);
  std::printf("without delay: round trip p50 %.2f ms\n", median(fast));
  EXPECT_LT(median(fast), 20.0);
}

TEST_F(NetTest, EachDirectionHasItsOwnDelay) {
  auto options = ImpairedNetworkOptions::clean();
  options.console.up.delay_ms = 60;
  options.console.down.delay_ms = 10;
  Net net(options);
  UdpLoop echo(udpSocket(net, Host::server, kPort), probeEcho());
  Fd console = udpSocket(net, Host::console);
  std::vector<double> down_ms;
  const auto rtt =
      probeRoundTrips(console.get(), addressOf(Net::kServerAddress, kPort), 25, 20, 300, &down_ms);
  ASSERT_GE(rtt.size(), 24u);
  std::vector<double> up_ms;
  for (size_t i = 0; i < rtt.size(); ++i) {
    up_ms.push_back(rtt[i] - down_ms[i]);
  }
  std::printf("console->server %.1f ms, server->console %.1f ms\n", median(up_ms), median(down_ms));
  EXPECT_GE(median(up_ms), 59.0);
  EXPECT_LE(median(up_ms), 100.0);
  EXPECT_GE(median(down_ms), 9.5);
  EXPECT_LE(median(down_ms), 45.0);
}

TEST_F(NetTest, JitterVariesTheDelayButKeepsTheOrder) {
  auto options = ImpairedNetworkOptions::clean();
  options.console.up.delay_ms = 20;
  options.console.up.jitter_ms = 15;
  Net net(options);
  Sink sink(net, Host::server, kPort);
  Fd console = udpSocket(net, Host::console);
  sendProbes(console.get(), addressOf(Net::kServerAddress, kPort), 300, 600);
  const auto seqs = sink.seqs();
  const auto delays = sink.oneWayMs();
  EXPECT_GE(seqs.size(), 299u);
  for (size_t i = 1; i < seqs.size(); ++i) {
    ASSERT_LT(seqs[i - 1], seqs[i]) << "reordered at " << i;
  }
  const auto [low, high] = std::minmax_element(delays.begin(), delays.end());
  std::printf("one-way 20 +- 15 ms: %.1f .. %.1f ms, p50 %.1f ms\n", *low, *high, median(delays));
  EXPECT_GE(*low, 4.5);
  EXPECT_LE(median(delays), 60.0);
  EXPECT_GE(*high - *low, 10.0) << "no jitter";
}

TEST_F(NetTest, LossIsWhatIsSetPerLink) {
  Net net(ImpairedNetworkOptions::clean());
  Sink sink(net, Host::server, kPort);
  Fd console = udpSocket(net, Host::console);
  const sockaddr_in to = addressOf(Net::kServerAddress, kPort);
  constexpr int kCount = 2000;
  sendProbes(console.get(), to, kCount, 1000);
  const double clean_pct = lostPct(sink.seqs(), kCount);
  std::printf("no loss set: %.2f %% lost\n", clean_pct);
  EXPECT_LT(clean_pct, 0.5);

  auto options = ImpairedNetworkOptions::clean();
  options.console.up.loss_pct = 2.0;
  net.configure(options);
  Sink lossy(net, Host::server, kPort + 1);
  sendProbes(console.get(), addressOf(Net::kServerAddress, kPort + 1), kCount, 1000);
  const double lossy_pct = lostPct(lossy.seqs(), kCount);
  std::printf("2 %% set on console up: %.2f %% lost\n", lossy_pct);
  EXPECT_GE(lossy_pct, 0.5);
  EXPECT_LE(lossy_pct, 5.0);
}

TEST_F(NetTest, DefaultProfileLosesAbout2PercentConsoleToRobot) {
  Net net;  // 1 % on the console's way up, 1 % on the robot's way down
  Relay relay(net);
  Sink robot(net, Host::robot, kPort);
  ASSERT_TRUE(registerRobot(relay, robot.fd()));
  Fd console = udpSocket(net, Host::console);
  constexpr int kCount = 2000;
  sendProbes(console.get(), addressOf(Net::kServerAddress, kPort), kCount, 1500);
  const double pct = lostPct(robot.seqs(), kCount);
  std::printf("default profile, console->robot: %.2f %% lost\n", pct);
  EXPECT_GE(pct, 0.5);
  EXPECT_LE(pct, 5.0);
}

TEST_F(NetTest, BandwidthIsCappedEachWay) {
  Net net(ImpairedNetworkOptions::uniform(37.5, 0.0, 2000));
  const double up = tcpBulkMbit(net, Host::console, true, 3.0);
  const double down = tcpBulkMbit(net, Host::console, false, 2.5);
  const auto stats = net.delayerStats();
  std::printf(
      "2 Mbit/s cap: up %.2f Mbit/s, down %.2f Mbit/s; delayers %.2f s CPU for %lu "
      "packets (%lu dropped)\n",
      up, down, stats.cpu_s, stats.packets, stats.dropped);
  EXPECT_GE(up, 1.4);
  EXPECT_LE(up, 2.4);
  EXPECT_GE(down, 1.4);
  EXPECT_LE(down, 2.4);
  EXPECT_EQ(stats.dropped, 0u);
}

TEST_F(NetTest, AnOutageStopsEverythingAndPassesAgainAfter) {
  Net net;
  std::atomic<int> at_server{0};
  std::atomic<int> at_console{0};
  std::mutex mutex;
  sockaddr_in console_public{};
  UdpLoop server(udpSocket(net, Host::server, kPort),
                 [&](int, const std::string&, const sockaddr_in& from) {
                   std::lock_guard<std::mutex> lock(mutex);
                   console_public = from;
                   ++at_server;
                 });
  UdpLoop console(udpSocket(net, Host::console),
                  [&](int, const std::string&, const sockaddr_in&) { ++at_console; });
  const sockaddr_in to_server = addressOf(Net::kServerAddress, kPort);
  // Both ways, independently: console -> server, and server -> the console's NAT mapping.
  auto traffic = [&](int ms) {
    for (int t = 0; t < ms; t += 20) {
      sendProbe(console.fd(), to_server, Probe{});
      sockaddr_in back{};
      {
        std::lock_guard<std::mutex> lock(mutex);
        back = console_public;
      }
      if (back.sin_port != 0) {
        sendProbe(server.fd(), back, Probe{});
      }
      std::this_thread::sleep_for(milliseconds(20));
    }
  };
  traffic(800);
  EXPECT_GT(at_server.load(), 20);
  EXPECT_GT(at_console.load(), 10);

  net.setOutage(true);
  traffic(300);  // what the delayers held when it began still comes out
  const int server_before = at_server.load();
  const int console_before = at_console.load();
  traffic(1500);
  EXPECT_EQ(at_server.load(), server_before) << "passed the outage towards the server";
  EXPECT_EQ(at_console.load(), console_before) << "passed the outage towards the console";

  net.setOutage(false);
  traffic(800);
  EXPECT_GT(at_server.load() - server_before, 20) << "did not recover towards the server";
  EXPECT_GT(at_console.load() - console_before, 20) << "did not recover towards the console";
}

}  // namespace
}  // namespace clickgo::test
