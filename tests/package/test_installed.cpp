// The installed programs, from the packages unpacked into a scratch root with dpkg-deb -x:
// --version, --check (the robot's files of /etc/clickgo, the presets of /usr/share/clickgo,
// found relative to the program), and a short run of the agent on the simulator driven by a
// console-side client, stopped with SIGTERM as systemd stops it. Under strace (when
// installed) the agent must open nothing in the source or build tree, and --check must
// open no socket (no DDS participant).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "clickgo/service/console_client.hpp"
#include "process_util.hpp"
#include "temp_dir.hpp"

namespace clickgo::package_test {
namespace {

namespace fs = std::filesystem;
using test_support::Child;
using test_support::SpawnOptions;
using test_support::TempDir;

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool waitUntil(const std::function<bool()>& pred, double timeout_s) {
  const double start = test_support::steadyNow();
  while (!pred()) {
    if (test_support::steadyNow() - start > timeout_s) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

/// strace (found by CMake) and allowed to trace here (a container may forbid ptrace), or
/// false: then what the programs open is not checked.
bool haveStrace() {
  static const bool usable = [] {
    std::error_code ec;
    if (std::string(CLICKGO_STRACE_BIN).empty() || !fs::exists(CLICKGO_STRACE_BIN, ec)) {
      return false;
    }
    SpawnOptions o;
    o.quiet = true;
    Child c = test_support::spawn(
        {CLICKGO_STRACE_BIN, "-f", "--seccomp-bpf", "-qq", "-o", "/dev/null", "/bin/true"}, o);
    return c.waitExit(30.0) == 0;
  }();
  return usable;
}

/// Runs argv to its end (at most timeout_s) with stdout and stderr in files; the exit code.
int run(const std::vector<std::string>& argv, const std::string& out, const std::string& err,
        const std::string& cwd, double timeout_s = 120.0) {
  SpawnOptions o;
  o.stdout_file = out;
  o.stderr_file = err;
  o.env = {{"QT_QPA_PLATFORM", "offscreen"}, {"CLICKGO_RESOURCES", ""}};
  o.die_with_parent = true;
  const fs::path here = fs::current_path();
  fs::current_path(cwd);  // the child starts here: nothing relative to the build tree
  Child c = test_support::spawn(argv, o);
  fs::current_path(here);
  return c.waitExit(timeout_s);
}

/// The lines of an strace output that name the source or the build tree.
std::vector<std::string> treeAccesses(const std::string& trace) {
  std::vector<std::string> hits;
  std::istringstream in(trace);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find(CLICKGO_SOURCE_DIR) != std::string::npos ||
        line.find(CLICKGO_BINARY_DIR) != std::string::npos) {
      hits.push_back(line);
    }
  }
  return hits;
}

/// The first child process of pid (the program strace started).
pid_t childOf(pid_t pid) {
  const std::string text =
      readFile("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children");
  std::istringstream in(text);
  pid_t child = -1;
  in >> child;
  return child;
}

class Installed : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = std::make_unique<TempDir>("clickgo_pkg_root");
    for (const auto& e : fs::directory_iterator(CLICKGO_PACKAGE_DIR)) {
      if (e.path().extension() == ".deb") {
        const std::string cmd = "dpkg-deb -x '" + e.path().string() + "' '" + root_->path() + "'";
        ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
      }
    }
  }
  static void TearDownTestSuite() { root_.reset(); }

  static std::string bin(const std::string& name) { return root_->path() + "/usr/bin/" + name; }
  static std::string etc(const std::string& name) { return root_->path() + "/etc/clickgo/" + name; }
  static std::string share(const std::string& name) {
    return root_->path() + "/usr/share/clickgo/" + name;
  }

  TempDir work_{"clickgo_pkg_work"};
  static std::unique_ptr<TempDir> root_;
};

std::unique_ptr<TempDir> Installed::root_;

TEST_F(Installed, EveryProgramPrintsItsVersion) {
  for (const char* p : {"clickgo-agent", "clickgo-agent-probe", "clickgo-console",
                        "clickgo-project", "clickgo-calibrate", "clickgo-bench"}) {
    ASSERT_TRUE(fs::exists(bin(p))) << p << " is in no package";
    const int rc = run({bin(p), "--version"}, work_.file("out"), work_.file("err"), work_.path());
    const std::string out = readFile(work_.file("out"));
    EXPECT_EQ(rc, 0) << p << ": " << readFile(work_.file("err"));
    EXPECT_NE(out.find(p), std::string::npos) << out;
    EXPECT_NE(out.find(CLICKGO_VERSION), std::string::npos) << out;
  }
}

TEST_F(Installed, CheckReadsTheRobotsFilesAndThePresetsAndOpensNoSocket) {
  const bool traced = haveStrace();
  std::vector<std::string> argv = {bin("clickgo-agent"),
                                   "--check",
                                   "--robot",
                                   etc("robot.yaml"),
                                   "--world",
                                   "open_space",
                                   "--link",
                                   share("links/lan.yaml")};
  if (traced) {
    argv.insert(argv.begin(), {CLICKGO_STRACE_BIN, "-f", "-qq", "-e", "trace=%file,socket", "-o",
                               work_.file("trace")});
  }
  const int rc = run(argv, work_.file("out"), work_.file("err"), work_.path());
  const std::string out = readFile(work_.file("out"));
  ASSERT_EQ(rc, 0) << out << readFile(work_.file("err"));
  // Robot and calibration from /etc/clickgo, world, navigator and link from /usr/share.
  for (const std::string& f :
       {etc("robot.yaml"), etc("webot_camera.yaml"), share("worlds/open_space.yaml"),
        share("nav/reactive.ini"), share("links/lan.yaml")}) {
    EXPECT_NE(out.find(f), std::string::npos) << f << " not reported:\n" << out;
  }
  EXPECT_NE(out.find("ok (5 files)"), std::string::npos) << out;
  if (!traced) {
    GTEST_SKIP() << "strace is not installed: what --check opens is not checked";
  }
  const std::string trace = readFile(work_.file("trace"));
  EXPECT_NE(trace.find(share("nav/reactive.ini")), std::string::npos) << "trace incomplete?";
  EXPECT_EQ(trace.find("socket(AF_INET"), std::string::npos) << "--check opened a socket";
  EXPECT_TRUE(treeAccesses(trace).empty()) << treeAccesses(trace).front();
}

TEST_F(Installed, CheckExits2NamingTheFileAndTheKey) {
  // The installed robot file without one required key, beside its calibration.
  std::string robot = readFile(etc("robot.yaml"));
  robot = std::regex_replace(robot, std::regex("\\n\\s*max_speed_mps:[^\\n]*"), "");
  const std::string bad = work_.write("robot.yaml", robot);
  fs::copy_file(etc("webot_camera.yaml"), work_.file("webot_camera.yaml"));
  const int rc = run({bin("clickgo-agent"), "--check", "--robot", bad, "--world", "open_space"},
                     work_.file("out"), work_.file("err"), work_.path());
  const std::string err = readFile(work_.file("err"));
  EXPECT_EQ(rc, 2) << err;
  EXPECT_NE(err.find(bad), std::string::npos) << err;
  EXPECT_NE(err.find("max_speed_mps"), std::string::npos) << err;
  // A security directory without its files.
  fs::create_directory(work_.file("security"));
  EXPECT_EQ(run({bin("clickgo-agent"), "--check", "--robot", etc("robot.yaml"), "--world",
                 "open_space", "--security", work_.file("security")},
                work_.file("out"), work_.file("err"), work_.path()),
            2);
  EXPECT_NE(readFile(work_.file("err")).find("identity_ca.pem"), std::string::npos)
      << readFile(work_.file("err"));
}

TEST_F(Installed, TheAgentRunsAsTheServiceDoesAndAConsoleDrivesIt) {
  const int domain = 150 + static_cast<int>(getpid() % 80);
  const std::string id = "pkgtest" + std::to_string(getpid());
  // The service's command line (/etc/clickgo/agent.conf), on a private domain and robot id.
  std::vector<std::string> argv = {
      bin("clickgo-agent"), "--robot",  etc("robot.yaml"),      "--world",    "open_space",
      "--log-json",         "--domain", std::to_string(domain), "--robot-id", id};
  const bool traced = haveStrace();
  if (traced) {
    argv.insert(argv.begin(), {CLICKGO_STRACE_BIN, "-f", "--seccomp-bpf", "-qq", "-e",
                               "trace=%file", "-o", work_.file("trace")});
  }
  SpawnOptions o;
  o.stdout_file = work_.file("events.jsonl");
  o.stderr_file = work_.file("agent.log");
  o.env = {{"CLICKGO_RESOURCES", ""}};
  o.die_with_parent = true;
  const fs::path here = fs::current_path();
  fs::current_path(work_.path());
  Child agent = test_support::spawn(argv, o);
  fs::current_path(here);
  ASSERT_GT(agent.pid, 0);

  service::ConsoleClientOptions c;
  c.domain_id = domain;
  c.robot_id = id;
  auto client = std::make_unique<service::ConsoleClient>(c);
  ASSERT_TRUE(waitUntil([&] { return client->robotAnnounced(id); }, 60.0))
      << readFile(work_.file("agent.log"));
  ASSERT_TRUE(waitUntil([&] { return client->inControl(); }, 20.0));
  ASSERT_TRUE(waitUntil([&] { return client->latestOdometry().has_value(); }, 20.0));
  const double x0 = client->latestOdometry()->pose.x_m;
  client->startJoystick(0.2, 0.0);
  const bool moved =
      waitUntil([&] { return client->latestOdometry()->pose.x_m > x0 + 0.15; }, 30.0);
  client->stopJoystick();
  EXPECT_TRUE(moved) << "the robot did not move forward under the joystick";

  // systemd's stop: SIGTERM to the agent; it stops the robot and exits 0.
  const pid_t target = traced ? childOf(agent.pid) : agent.pid;
  ASSERT_GT(target, 0);
  ASSERT_EQ(kill(target, SIGTERM), 0);
  EXPECT_EQ(agent.waitExit(30.0), 0) << readFile(work_.file("agent.log"));
  client.reset();

  bool link_up = false, stopped = false;
  std::istringstream events(readFile(work_.file("events.jsonl")));
  std::string line;
  while (std::getline(events, line)) {
    const nlohmann::json j = nlohmann::json::parse(line);  // one JSON object per line
    link_up = link_up || (j["event"] == "link" && j["state"] == "up");
    stopped = stopped || (j["event"] == "stop" && j["cause"] == "shutdown");
  }
  EXPECT_TRUE(link_up);
  EXPECT_TRUE(stopped) << "no stop event before exit";
  if (traced) {
    const std::string trace = readFile(work_.file("trace"));
    EXPECT_NE(trace.find(share("nav/reactive.ini")), std::string::npos) << "trace incomplete?";
    const auto hits = treeAccesses(trace);
    EXPECT_TRUE(hits.empty()) << hits.size() << " accesses, first: " << hits.front();
  }
}

}  // namespace
}  // namespace clickgo::package_test
