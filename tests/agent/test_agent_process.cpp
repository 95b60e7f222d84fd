// The real clickgo-agent binary: JSON log lines, clean exit on SIGTERM/SIGINT (exit 0, no
// /dev/shm file of that process left), the announcement gone when it stops, exit 2 on errors.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "agent_test_util.hpp"
#include "clickgo/service/console_client.hpp"

namespace clickgo::service {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<nlohmann::json> jsonLines(const std::string& text) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) {
      lines.push_back(nlohmann::json::parse(line));  // every line must be JSON
    }
  }
  return lines;
}

void runAndStop(int sig) {
  const int domain = test::privateDomain();
  const std::string id = test::privateRobotId() + (sig == SIGINT ? "i" : "t");
  const std::string out = "/tmp/clickgo_agent_test_" + std::to_string(getpid()) + ".jsonl";
  test::Child agent = test::spawn(
      {CLICKGO_AGENT_BIN, "--robot", std::string(CLICKGO_TEST_RESOURCES) + "/robots/webot.yaml",
       "--world", "open_space", "--robot-id", id, "--domain", std::to_string(domain), "--log-json"},
      out);
  ASSERT_GT(agent.pid, 0);
  ConsoleClientOptions c;
  c.domain_id = domain;
  c.robot_id = id;
  // The binary uses the default transports; the client does too so they meet.
  auto owned_client = std::make_unique<ConsoleClient>(c);
  ConsoleClient& client = *owned_client;
  ASSERT_GE(test::waitUntil([&] { return client.robotAnnounced(id); }, 30.0, 0.01), 0.0);
  transport::VideoFrame frame;
  ASSERT_TRUE(client.waitForFrame(10.0, &frame));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // a sim_truth line or two
  // Every file the agent maps (its own, and this process's, which it talks to over shared
  // memory): once both have stopped, none may be left.
  const auto shm = test::shmFilesOf(agent.pid);
  EXPECT_FALSE(shm.empty()) << "expected Fast DDS shared memory in use";
  EXPECT_EQ(agent.signalAndWait(sig, 20.0), 0);
  EXPECT_GE(test::waitUntil([&] { return client.robotGone(id); }, 5.0, 0.01), 0.0)
      << "announcement did not disappear";
  owned_client.reset();
  for (const auto& f : shm) {
    EXPECT_FALSE(test::fileExists(f)) << f << " left behind";
  }

  const auto lines = jsonLines(readFile(out));
  std::remove(out.c_str());
  bool link_up = false, truth = false, shutdown = false;
  for (const auto& j : lines) {
    ASSERT_TRUE(j.contains("t"));
    ASSERT_TRUE(j["t"].is_number());
    const std::string ev = j["event"];
    if (ev == "link" && j["state"] == "up") {
      link_up = true;
    }
    if (ev == "sim_truth") {
      truth = j["x"].is_number() && j["y"].is_number() && j["yaw"].is_number();
    }
    if (ev == "stop" && j["cause"] == "shutdown") {
      shutdown = true;
    }
  }
  EXPECT_TRUE(link_up);
  EXPECT_TRUE(truth);
  EXPECT_TRUE(shutdown);
}

TEST(AgentProcess, SigtermStopsCleanly) {
  runAndStop(SIGTERM);
}

TEST(AgentProcess, SigintStopsCleanly) {
  runAndStop(SIGINT);
}

TEST(AgentProcess, ConfigurationErrorsExit2) {
  test::Child a = test::spawn({CLICKGO_AGENT_BIN, "--robot", "/nonexistent/robot.yaml", "--world",
                               "open_space", "--domain", "5"});
  EXPECT_EQ(a.waitExit(20.0), 2);
  test::Child b = test::spawn({CLICKGO_AGENT_BIN, "--robot", "webot", "--hardware", "base.yaml"});
  EXPECT_EQ(b.waitExit(20.0), 2);
  test::Child c = test::spawn(
      {CLICKGO_AGENT_BIN, "--robot", "webot", "--world", "open_space", "--domain", "233"});
  EXPECT_EQ(c.waitExit(20.0), 2);
}

TEST(AgentProcess, ABadLinkProfileExits2NamingFileAndKey) {
  const std::string base = "/tmp/clickgo_agent_link_" + std::to_string(getpid());
  const std::string bad = base + ".yaml";
  const std::string out = base + ".out";
  {
    std::ofstream f(bad);
    f << "link:\n  transport: tcp\n  tcp:\n    listen_port: 70000\n";
  }
  test_support::SpawnOptions o;
  o.stdout_file = out;
  o.quiet = true;  // stderr to the file as well
  const std::string robot = std::string(CLICKGO_TEST_RESOURCES) + "/robots/webot.yaml";
  test::Child a =
      test_support::spawn({CLICKGO_AGENT_BIN, "--robot", robot, "--world", "open_space", "--domain",
                           std::to_string(test::privateDomain()), "--link", bad},
                          o);
  EXPECT_EQ(a.waitExit(20.0), 2);
  const std::string text = readFile(out);
  EXPECT_NE(text.find(bad + ": link.tcp.listen_port"), std::string::npos) << text;
  test::Child b =
      test_support::spawn({CLICKGO_AGENT_BIN, "--robot", robot, "--world", "open_space", "--domain",
                           std::to_string(test::privateDomain()), "--link", base + ".absent.yaml"},
                          o);
  EXPECT_EQ(b.waitExit(20.0), 2);
  EXPECT_NE(readFile(out).find(base + ".absent.yaml"), std::string::npos) << readFile(out);
  std::remove(bad.c_str());
  std::remove(out.c_str());
}

}  // namespace
}  // namespace clickgo::service
