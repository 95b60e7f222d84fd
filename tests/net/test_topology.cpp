// The topology of ImpairedNetwork is what its header says: both sides reach the server, through
// NAT; nobody reaches a private address from outside; everything goes away at the end.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <mutex>
#include <set>
#include <thread>

#include "net_fixture.hpp"
#include "net_probe.hpp"
#include "netns_util.hpp"

namespace clickgo::test {
namespace {

using Net = ImpairedNetwork;

struct Ping {
  Host from;
  std::string to;
  bool expect_reply;
};

TEST_F(NetTest, BothSidesReachTheServerButNotEachOthersLan) {
  Net net;  // the default profile: the checks hold under delay and loss too
  // A WAN host that knows the private prefixes and routes them to the routers still gets
  // nowhere: the routers let in only the replies of what went out.
  net.run(Host::server, {"ip", "route", "add", "10.71.1.0/24", "via", Net::kConsolePublicAddress});
  net.run(Host::server, {"ip", "route", "add", "10.71.2.0/24", "via", Net::kRobotPublicAddress});
  const Ping pings[] = {
      {Host::console, Net::kServerAddress, true},  {Host::robot, Net::kServerAddress, true},
      {Host::console, Net::kRobotAddress, false},  {Host::robot, Net::kConsoleAddress, false},
      {Host::server, Net::kConsoleAddress, false}, {Host::server, Net::kRobotAddress, false}};
  // All at once (each failing one waits its 1 s deadline).
  std::vector<NetProcess*> running;
  for (const Ping& p : pings) {
    running.push_back(&net.spawn(p.from, {"ping", "-n", "-c", "3", "-i", "0.2", "-w", "1", p.to}));
  }
  for (size_t i = 0; i < running.size(); ++i) {
    const int status = running[i]->wait(10.0);
    const std::string seen = net.netnsName(pings[i].from) + " -> " + pings[i].to + ": " +
                             running[i]->stdoutText() + running[i]->stderrText();
    if (pings[i].expect_reply) {
      EXPECT_EQ(status, 0) << seen;
    } else {
      EXPECT_EQ(status, 1) << seen;  // 1: ran, no reply (2 or 127 would be a broken test)
      EXPECT_NE(seen.find(" 0 received"), std::string::npos) << seen;
    }
  }
}

TEST_F(NetTest, TheServerSeesThePublicAddressesAndOnlyRepliesGetIn) {
  Net net(ImpairedNetworkOptions::clean());
  std::mutex mutex;
  std::set<std::string> sources;
  UdpLoop server(udpSocket(net, Host::server, 7100),
                 [&](int fd, const std::string& data, const sockaddr_in& from) {
                   {
                     std::lock_guard<std::mutex> lock(mutex);
                     sources.insert(ipOf(from));
                   }
                   probeEcho()(fd, data, from);
                 });
  const sockaddr_in to_server = addressOf(Net::kServerAddress, 7100);
  Fd console = udpSocket(net, Host::console);
  Fd robot = udpSocket(net, Host::robot, 7101);
  EXPECT_EQ(probeRoundTrips(console.get(), to_server, 5, 10, 200).size(), 5u);
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_EQ(sources, std::set<std::string>{Net::kConsolePublicAddress});
  }

  // Before the robot sent anything, what the server sends to its router's address (the port
  // the robot will use) or, routed, to its private address is dropped.
  net.run(Host::server, {"ip", "route", "add", "10.71.2.0/24", "via", Net::kRobotPublicAddress});
  std::atomic<int> robot_got{0};
  UdpLoop robot_loop(std::move(robot),
                     [&](int, const std::string&, const sockaddr_in&) { ++robot_got; });
  for (const char* address : {Net::kRobotPublicAddress, Net::kRobotAddress}) {
    for (int i = 0; i < 5; ++i) {
      sendProbe(server.fd(), addressOf(address, 7101), Probe{});
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(robot_got.load(), 0) << "the server got in to the robot unasked";

  // Once the robot has sent, the replies get in (the echo answers the router's address).
  sendProbe(robot_loop.fd(), to_server, Probe{});
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (robot_got.load() == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(robot_got.load(), 1);
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(sources, (std::set<std::string>{Net::kConsolePublicAddress, Net::kRobotPublicAddress}));
}

TEST_F(NetTest, SpawnRunsInTheNamespaceAndCapturesOutput) {
  Net net(ImpairedNetworkOptions::clean());
  NetProcess& p =
      net.spawn(Host::robot, {"sh", "-c", "ip -4 -o addr show dev eth0; echo $CG_X >&2"},
                {{"CG_X", "from-env"}});
  EXPECT_EQ(p.wait(10.0), 0);
  EXPECT_NE(p.stdoutText().find(std::string(Net::kRobotAddress) + "/24"), std::string::npos)
      << p.stdoutText();
  EXPECT_EQ(p.stderrText(), "from-env\n");
  NetProcess& sleeper = net.spawn(Host::console, {"sleep", "30"});
  EXPECT_TRUE(sleeper.running());
  EXPECT_EQ(sleeper.terminate(), 128 + SIGTERM);
  EXPECT_FALSE(sleeper.running());
}

TEST_F(NetTest, EverythingGoesAwayWithTheNetwork) {
  std::vector<pid_t> inside;
  {
    Net net;
    EXPECT_EQ(Net::namespacesOf().size(), 5u);
    net.spawn(Host::robot, {"sleep", "60"});
    // The sleeper joins its namespace in the child after fork: give it a moment.
    for (int i = 0; i < 100 && inside.size() < 3u; ++i) {
      if (i > 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      inside.clear();
      for (Host host :
           {Host::console, Host::router_console, Host::server, Host::router_robot, Host::robot}) {
        const auto pids = processesInNetns(net.netnsPath(host));
        inside.insert(inside.end(), pids.begin(), pids.end());
      }
    }
    EXPECT_EQ(inside.size(), 3u) << "the sleeper and the two routers' delayers";
  }
  EXPECT_TRUE(Net::namespacesOf().empty());
  for (pid_t pid : inside) {
    EXPECT_NE(kill(pid, 0), 0) << pid << " outlived the network";
  }
}

TEST_F(NetTest, NamespacesOfDeadTestProcessesAreRemoved) {
  // A pid that is surely dead: a child that has ended and been reaped.
  const pid_t dead = fork();
  if (dead == 0) {
    _exit(0);
  }
  ASSERT_GT(dead, 0);
  waitpid(dead, nullptr, 0);
  const std::string stale = "cgn" + std::to_string(dead) + "-0c";
  ASSERT_EQ(runInNetns({"ip", "netns", "add", stale}, "", scratchPath(), nullptr, 10.0), 0);
  EXPECT_EQ(Net::namespacesOf(dead).size(), 1u);
  EXPECT_GE(Net::removeStaleNamespaces(), 1);
  EXPECT_TRUE(Net::namespacesOf(dead).empty());
  // Those of a live process stay (this one's, while a network exists).
  Net net(ImpairedNetworkOptions::clean());
  Net::removeStaleNamespaces();
  EXPECT_EQ(Net::namespacesOf().size(), 5u);
}

}  // namespace
}  // namespace clickgo::test
