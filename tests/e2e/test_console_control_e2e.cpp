// Two real consoles on one real agent (simulator), side by side under Xvfb, driven with real
// X events (xdotool):
//
// 1. The first console takes control by itself and says "You are driving"; the second says
//    "Watching — <first's name> is driving", and its drive keys do not move the robot.
// 2. The first console is killed (SIGKILL). The second presses Take control (Ctrl+T), says
//    "You are driving" and drives: holding Up moves the robot (agent sim_truth).
//
// Each console prints "control: <what its window says>" on stdout when that changes.
// Screenshots go to artefacts/ beside this test's binary (console_control_driving.png,
// console_control_watching.png, console_control_taken_over.png).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>

#include "e2e_util.hpp"

namespace {

using clickgo::e2e::Child;
using clickgo::e2e::JsonLogFollower;
using clickgo::e2e::nowS;
using clickgo::e2e::run;
using clickgo::e2e::waitForText;

const std::string kBin = CLICKGO_E2E_BIN_DIR;
const std::string kRes = CLICKGO_E2E_RESOURCE_DIR;
const std::string kArt = CLICKGO_E2E_ARTEFACT_DIR;

// The Xvfb screen (CMakeLists.txt) holds the two windows side by side.
constexpr int kWidth = 1100;
constexpr int kHeight = 800;
constexpr int kSecondX = 1120;

std::string agentPath() {
  const char* env = std::getenv("CLICKGO_AGENT");
  return env != nullptr ? env : kBin + "/clickgo-agent";
}

void sleepS(double s) {
  ::usleep(static_cast<useconds_t>(s * 1e6));
}

/// The screen area of one console window.
bool screenshot(const std::string& name, int x) {
  int rc = 0;
  run("import -window root -crop " + std::to_string(kWidth) + "x" + std::to_string(kHeight) + "+" +
          std::to_string(x) + "+0 +repage '" + kArt + "/" + name + "' 2>/dev/null",
      &rc);
  return rc == 0;
}

/// Finds the window of a console by its pid and puts it at (x, 0).
std::string placeWindow(pid_t pid, int x) {
  const std::string wid = run("timeout 30 xdotool search --sync --onlyvisible --all --pid " +
                              std::to_string(pid) + " --name '^ClickGo' | head -1");
  if (!wid.empty()) {
    run("xdotool windowmove " + wid + " " + std::to_string(x) + " 0 windowsize " + wid + " " +
        std::to_string(kWidth) + " " + std::to_string(kHeight));
  }
  return wid;
}

/// Keys go to the window under the pointer (no window manager): the pointer goes over the
/// console's side panel, below its buttons, away from the video (no hover preview).
void pointAt(int window_x) {
  run("xdotool mousemove " + std::to_string(window_x + kWidth - 160) + " " +
      std::to_string(kHeight - 20));
  sleepS(0.3);
}

double distance(const clickgo::e2e::LogEvent& a, const clickgo::e2e::LogEvent& b) {
  return std::hypot(a.j.value("x", 0.0) - b.j.value("x", 0.0),
                    a.j.value("y", 0.0) - b.j.value("y", 0.0));
}

/// Holds a key for hold_s; returns how far the robot moved (sim truth), -1 if unknown.
double holdKeyAndMeasure(const JsonLogFollower& log, const std::string& key, double hold_s) {
  const auto before = log.lastTruth();
  run("xdotool keydown " + key);
  sleepS(hold_s);
  run("xdotool keyup " + key);
  sleepS(0.6);
  const auto after = log.lastTruth();
  return before && after ? distance(*before, *after) : -1.0;
}

}  // namespace

TEST(ConsoleControlEndToEnd, OneDrivesOneWatchesTheWatcherTakesOverWhenTheDriverDies) {
  ::mkdir(kArt.c_str(), 0755);
  const std::string world_file = kRes + "/worlds/open_space.yaml";
  const std::string robot_file = kRes + "/robots/webot.yaml";
  std::random_device rd;
  const int domain = 150 + static_cast<int>(rd() % 80);
  const std::string robot_id = "e2e-ctl-" + std::to_string(::getpid());
  char tmpl_a[] = "/tmp/clickgo-e2e-a-XXXXXX";
  char tmpl_b[] = "/tmp/clickgo-e2e-b-XXXXXX";
  const std::string tmp_a = ::mkdtemp(tmpl_a);
  const std::string tmp_b = ::mkdtemp(tmpl_b);
  const std::string out_a = kArt + "/control_console_a.stdout";
  const std::string out_b = kArt + "/control_console_b.stdout";
  for (const std::string& old : {out_a, out_b, kArt + "/control_agent.jsonl"}) {
    ::unlink(old.c_str());
  }

  Child agent({agentPath(), "--robot", robot_file, "--world", world_file, "--domain",
               std::to_string(domain), "--robot-id", robot_id, "--log-json"},
              kArt + "/control_agent.jsonl", kArt + "/control_agent.stderr");
  JsonLogFollower log(kArt + "/control_agent.jsonl");
  auto console = [&](const std::string& name, const std::string& out, const std::string& home) {
    return std::make_unique<Child>(
        std::vector<std::string>{kBin + "/clickgo-console", "--domain", std::to_string(domain),
                                 "--robot-id", robot_id, "--name", name},
        out, out + ".stderr", std::map<std::string, std::string>{{"XDG_CONFIG_HOME", home}});
  };

  // 1. The first console drives by itself.
  auto alice = console("alice@desk1", out_a, tmp_a);
  ASSERT_FALSE(placeWindow(alice->pid(), 0).empty()) << "the first console's window";
  ASSERT_TRUE(log.waitFor("sim_truth", "", 0.0, 60.0)) << "the agent logs no sim_truth";
  ASSERT_TRUE(waitForText(out_a, "control: You are driving", 30.0))
      << "the first console did not take control by itself (" << out_a << ")";

  // The second one watches.
  auto bob = console("bob@desk2", out_b, tmp_b);
  ASSERT_FALSE(placeWindow(bob->pid(), kSecondX).empty()) << "the second console's window";
  ASSERT_TRUE(waitForText(out_b, "control: Watching — alice@desk1 is driving", 30.0))
      << "the second console does not say who drives (" << out_b << ")";
  sleepS(1.5);  // video on both
  pointAt(0);
  EXPECT_TRUE(screenshot("console_control_driving.png", 0));

  // The watcher's Up key does not move the robot (and says why); the driver's does.
  pointAt(kSecondX);
  const double watched = holdKeyAndMeasure(log, "Up", 1.5);
  std::printf("[figure] watcher held Up for 1.5 s: robot moved %.3f m\n", watched);
  EXPECT_GE(watched, 0.0);
  EXPECT_LT(watched, 0.02) << "a watching console drove the robot";
  // Its preview still works: the pointer over the floor in its video.
  run("xdotool mousemove " + std::to_string(kSecondX + 390) + " 590");
  sleepS(0.8);
  EXPECT_TRUE(screenshot("console_control_watching.png", kSecondX));
  pointAt(0);
  const double driven = holdKeyAndMeasure(log, "Up", 1.5);
  std::printf("[figure] driver held Up for 1.5 s: robot moved %.3f m\n", driven);
  EXPECT_GT(driven, 0.1) << "the driving console did not drive";

  // 2. The driver dies; the watcher takes control with Ctrl+T (the agent grants it once the
  //    driver's link is lost, so it is pressed again until it is).
  const double t_kill = nowS();
  alice->signal(SIGKILL);
  alice->stop(SIGKILL, 2.0);
  pointAt(kSecondX);
  std::optional<std::size_t> taken;
  const std::size_t watched_until = clickgo::e2e::readFile(out_b).size();
  for (int attempt = 0; attempt < 15 && !taken; ++attempt) {
    run("xdotool key ctrl+t");
    taken = waitForText(out_b, "control: You are driving", 1.0, watched_until);
  }
  ASSERT_TRUE(taken) << "Take control (Ctrl+T) did not make the second console the driver";
  std::printf("[figure] driver killed -> watcher driving after Ctrl+T: %.1f s\n", nowS() - t_kill);
  sleepS(0.8);
  EXPECT_TRUE(screenshot("console_control_taken_over.png", kSecondX));
  const double after = holdKeyAndMeasure(log, "Up", 2.0);
  std::printf("[figure] new driver held Up for 2.0 s: robot moved %.3f m\n", after);
  EXPECT_GT(after, 0.1) << "the console that took control cannot drive";

  // A clean quit gives control back and ends with exit 0.
  EXPECT_EQ(bob->stop(SIGTERM, 10.0), 0) << "the second console's exit status";
  agent.stop(SIGINT, 5.0);
  run("rm -rf '" + tmp_a + "' '" + tmp_b + "'");
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (const auto skip = clickgo::e2e::whyNotRunnable(agentPath())) {
    std::printf("SKIPPED: %s\n", skip->c_str());
    return 77;
  }
  return RUN_ALL_TESTS();
}
