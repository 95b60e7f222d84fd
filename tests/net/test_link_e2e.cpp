// The product through the impaired network: a console behind NAT (150 ms round trip to the
// robot, about 2 % loss each way, 2 Mbit/s) drives a robot whose agent listens on a reachable
// address (the server namespace: a robot with a public address or a port forward), over TCP
// with the link profiles, H.264 video. Functional checks only, with bounds wide enough for a
// loaded machine; the figures are clickgo-link-bench's.

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "link_test_util.hpp"
#include "net_fixture.hpp"
#include "temp_dir.hpp"

namespace clickgo::test {
namespace {

using Net = ImpairedNetwork;

/// A console side of 75 ms each way and 1 % loss each way, 2 Mbit/s: with the agent in the
/// server namespace, 150 ms round trip and about 2 % loss between console and agent.
ImpairedNetworkOptions consoleFarAway() {
  ImpairedNetworkOptions o = ImpairedNetworkOptions::clean();
  o.console.up = {75.0, 0.0, 1.0, 2000};
  o.console.down = {75.0, 0.0, 1.0, 2000};
  return o;
}

class LinkE2e : public NetTest {
 protected:
  void SetUp() override {
    NetTest::SetUp();
    if (IsSkipped()) {
      return;
    }
    // No wan_address: the server's address is the agent's own (a wan_address multiplies the
    // bytes sent with Fast DDS 2.9.1, docs/LINK.md).
    robot_link_ = writeFile(dir_.path() + "/robot.yaml",
                            "link:\n  transport: tcp\n  tcp:\n    listen_port: 7700\n");
    console_link_ = writeFile(dir_.path() + "/console.yaml",
                              "link:\n  transport: tcp\n  tcp:\n    peers: [\"10.70.0.1:7700\"]\n");
  }
  std::vector<std::string> agentArgs() const {
    return {CLICKGO_AGENT_BIN,
            "--robot",
            "webot",
            "--world",
            "open_space",
            "--robot-id",
            "netbot",
            "--domain",
            "7",
            "--link",
            robot_link_,
            "--video",
            "h264",
            "--video-kbps",
            "800",
            "--log-json"};
  }
  std::vector<std::string> consoleArgs(double seconds, bool click = true) const {
    std::vector<std::string> a = {CLICKGO_LINK_CONSOLE_BIN,
                                  "--domain",
                                  "7",
                                  "--robot-id",
                                  "netbot",
                                  "--link",
                                  console_link_,
                                  "--seconds",
                                  std::to_string(seconds)};
    if (!click) {
      a.push_back("--no-click");
    }
    return a;
  }

  test_support::TempDir dir_;
  std::string robot_link_, console_link_;
};

TEST_F(LinkE2e, AConsoleBehindNatClicksAndTheRobotArrivesOnH264Video) {
  Net net(consoleFarAway());
  NetProcess& agent = net.spawn(Host::server, agentArgs());
  NetProcess& console = net.spawn(Host::console, consoleArgs(40.0));
  const int rc = console.wait(90.0);
  if (rc != 0) {
    console.kill();
  }
  ASSERT_EQ(rc, 0) << "console stdout:\n"
                   << console.stdoutText() << "\nconsole stderr:\n"
                   << console.stderrText() << "\nagent stdout:\n"
                   << agent.stdoutText().substr(0, 3000) << "\nagent stderr:\n"
                   << agent.stderrText();
  const auto j = lastJsonLine(console.stdoutText());
  ASSERT_TRUE(j.is_object()) << console.stdoutText();
  std::printf("[figures] through the impaired network: %s\n", j.dump().c_str());
  EXPECT_TRUE(j["in_control"].get<bool>()) << j.dump();
  EXPECT_TRUE(j["clicked"].get<bool>()) << j.dump();
  EXPECT_TRUE(j["arrived"].get<bool>()) << j.dump() << "\n" << agent.stdoutText();
  EXPECT_GT(j["frames_decoded"].get<double>(), 300) << j.dump();
  EXPECT_GT(j["rtt_ms"].get<double>(), 120.0) << "the link's 150 ms: " << j.dump();
  EXPECT_LT(j["kbps"].get<double>(), 2000.0) << j.dump();
  EXPECT_EQ(agent.terminate(), 0) << agent.stderrText();
}

// A 10 s outage of the console's side: the robot stops (link lost), and the link comes back
// by itself. After the leases expire Fast DDS 2.9.1 leaves the console's node deaf (the
// robot keeps writing on the dead connection): the console makes a new node when the robot
// has been silent 3 s (DdsBridge::relinkIfDeaf; the stand-in does the same), which the
// agent sees as a console that takes control again.
TEST_F(LinkE2e, AnOutageStopsTheRobotAndTheLinkComesBackByItself) {
  Net net(consoleFarAway());
  NetProcess& agent = net.spawn(Host::server, agentArgs());
  NetProcess& console = net.spawn(Host::console, consoleArgs(60.0, /*click=*/false));
  const auto logged = [&](const std::string& what, std::size_t from = 0) {
    return agent.stdoutText().find(what, from);
  };
  // The link comes up.
  const auto wait = [&](const std::function<bool()>& pred, double timeout_s) {
    for (int i = 0; i < static_cast<int>(timeout_s / 0.05); ++i) {
      if (pred()) {
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return pred();
  };
  ASSERT_TRUE(wait([&] { return logged("\"state\":\"up\"") != std::string::npos; }, 40.0))
      << agent.stdoutText() << console.stderrText();
  const std::size_t mark = agent.stdoutText().size();
  net.setOutage(true, Side::console);
  EXPECT_TRUE(wait([&] { return logged("\"state\":\"lost\"", mark) != std::string::npos; }, 5.0))
      << agent.stdoutText().substr(mark);
  std::this_thread::sleep_for(std::chrono::seconds(10));
  const std::size_t back = agent.stdoutText().size();
  net.setOutage(false, Side::console);
  EXPECT_TRUE(wait([&] { return logged("\"state\":\"up\"", back) != std::string::npos; }, 30.0))
      << "the link came back by itself\n"
      << agent.stdoutText().substr(mark);
  console.terminate();
  EXPECT_EQ(agent.terminate(), 0) << agent.stderrText();
}

}  // namespace
}  // namespace clickgo::test
