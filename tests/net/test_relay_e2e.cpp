// Both behind NAT: the robot and the console each dial out to clickgo-relay on the server
// (the only reachable host), through the default impaired network: 150 ms round trip, about
// 2 % loss each way, 2 Mbit/s. The robot's agent is a TCP client of the relay's robot ports,
// the consoles TCP clients of its console port. Functional checks with bounds wide enough
// for a loaded machine; the figures are printed ([figures]) and in docs/FIGURES.md.

#include <chrono>
#include <cstdio>
#include <functional>
#include <thread>

#include "link_test_util.hpp"
#include "net_fixture.hpp"
#include "temp_dir.hpp"

namespace clickgo::test {
namespace {

using Net = ImpairedNetwork;

bool waitFor(const std::function<bool()>& pred, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return pred();
}

class RelayE2e : public NetTest {
 protected:
  void SetUp() override {
    NetTest::SetUp();
    if (IsSkipped()) {
      return;
    }
    robot_link_ = writeFile(dir_.path() + "/robot.yaml",
                            "link:\n  transport: tcp\n  tcp:\n    peers: [\"10.70.0.1:7700\"]\n");
    console_link_ = writeFile(dir_.path() + "/console.yaml",
                              "link:\n  transport: tcp\n  tcp:\n    peers: [\"10.70.0.1:7800\"]\n");
  }
  std::vector<std::string> relayArgs() const {
    return {CLICKGO_RELAY_BIN, "--robot-id", "natbot",         "--domain", "8",
            "--robot-port",    "7700",       "--console-port", "7800"};
  }
  std::vector<std::string> agentArgs() const {
    return {CLICKGO_AGENT_BIN,
            "--robot",
            "webot",
            "--world",
            "open_space",
            "--robot-id",
            "natbot",
            "--domain",
            "8",
            "--link",
            robot_link_,
            "--video",
            "h264",
            "--video-kbps",
            "800",
            "--log-json"};
  }
  std::vector<std::string> consoleArgs(double seconds, bool click) const {
    std::vector<std::string> a = {CLICKGO_LINK_CONSOLE_BIN,
                                  "--domain",
                                  "8",
                                  "--robot-id",
                                  "natbot",
                                  "--link",
                                  console_link_,
                                  "--seconds",
                                  std::to_string(seconds)};
    if (!click) {
      a.push_back("--no-click");
    }
    return a;
  }
  static std::string logs(NetProcess& relay, NetProcess& agent) {
    return "\nrelay stdout:\n" + relay.stdoutText() + "\nrelay stderr:\n" + relay.stderrText() +
           "\nagent stdout (start):\n" + agent.stdoutText().substr(0, 3000) + "\nagent stderr:\n" +
           agent.stderrText();
  }

  test_support::TempDir dir_;
  std::string robot_link_, console_link_;
};

TEST_F(RelayE2e, AConsoleBehindNatDrivesARobotBehindNatThroughTheRelay) {
  Net net;  // the default: 4 legs of 37.5 ms, 1 % loss on each router, 2 Mbit/s
  NetProcess& relay = net.spawn(Host::server, relayArgs());
  NetProcess& agent = net.spawn(Host::robot, agentArgs());
  NetProcess& console = net.spawn(Host::console, consoleArgs(40.0, /*click=*/true));
  const int rc = console.wait(90.0);
  if (rc != 0) {
    console.kill();
  }
  ASSERT_EQ(rc, 0) << "console stdout:\n"
                   << console.stdoutText() << "\nconsole stderr:\n"
                   << console.stderrText() << logs(relay, agent);
  const auto j = lastJsonLine(console.stdoutText());
  ASSERT_TRUE(j.is_object()) << console.stdoutText();
  std::printf("[figures] both behind NAT, through the relay: %s\n", j.dump().c_str());
  EXPECT_TRUE(j["in_control"].get<bool>()) << j.dump() << logs(relay, agent);
  EXPECT_TRUE(j["clicked"].get<bool>()) << j.dump();
  EXPECT_TRUE(j["arrived"].get<bool>()) << j.dump() << logs(relay, agent);
  EXPECT_GT(j["frames_decoded"].get<double>(), 300) << j.dump();
  EXPECT_GT(j["rtt_ms"].get<double>(), 120.0) << "the path's 150 ms: " << j.dump();
  EXPECT_LT(j["kbps"].get<double>(), 2000.0) << j.dump();
  EXPECT_NE(relay.stdoutText().find("\"state\":\"active\""), std::string::npos)
      << relay.stdoutText();
  EXPECT_EQ(agent.terminate(), 0) << agent.stderrText();
  EXPECT_EQ(relay.terminate(), 0) << relay.stderrText();
}

// One console drives through the relay, the second one watches: it sees the video, is not
// in control, and its commands other than stop are not forwarded.
TEST_F(RelayE2e, ASecondConsoleWatchesWhileTheFirstDrives) {
  // Latency on every leg, as on any real network: Fast DDS 2.9.1's TCP handshake can race
  // itself on a path without any (link_profile.hpp).
  Net net(ImpairedNetworkOptions::uniform(10.0, 0.0, 0));
  NetProcess& relay = net.spawn(Host::server, relayArgs());
  NetProcess& agent = net.spawn(Host::robot, agentArgs());
  NetProcess& driver = net.spawn(Host::console, consoleArgs(45.0, /*click=*/true));
  ASSERT_TRUE(
      waitFor([&] { return driver.stderrText().find("in control") != std::string::npos; }, 40.0))
      << driver.stderrText() << logs(relay, agent);
  NetProcess& watcher = net.spawn(Host::console, consoleArgs(15.0, /*click=*/false));
  const int watcher_rc = watcher.wait(60.0);
  ASSERT_EQ(watcher_rc, 0) << watcher.stderrText();
  const auto w = lastJsonLine(watcher.stdoutText());
  ASSERT_TRUE(w.is_object()) << watcher.stdoutText();
  EXPECT_FALSE(w["in_control"].get<bool>())
      << "the second console took control: " << w.dump() << logs(relay, agent);
  EXPECT_GT(w["frames_decoded"].get<double>(), 50) << "the watcher sees the video: " << w.dump();
  const int driver_rc = driver.wait(90.0);
  ASSERT_EQ(driver_rc, 0) << driver.stderrText();
  const auto d = lastJsonLine(driver.stdoutText());
  EXPECT_TRUE(d["in_control"].get<bool>()) << d.dump();
  EXPECT_TRUE(d["arrived"].get<bool>()) << d.dump() << logs(relay, agent);
  EXPECT_NE(relay.stdoutText().find("\"state\":\"watching\""), std::string::npos)
      << relay.stdoutText();
  EXPECT_EQ(agent.terminate(), 0) << agent.stderrText();
  EXPECT_EQ(relay.terminate(), 0) << relay.stderrText();
}

}  // namespace
}  // namespace clickgo::test
