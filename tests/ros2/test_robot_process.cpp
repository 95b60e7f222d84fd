/// @file test_robot_process.cpp
/// @brief The clickgo-ros2-robot program as a process: its odometry, scan and camera reach
/// the ROS 2 drivers of this process at plausible rates, cmd_vel moves it, SIGTERM ends it
/// with exit 0, bad arguments with exit 2 and a message naming the problem.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "clickgo/ros2/drivers.hpp"
#include "process_util.hpp"
#include "ros2_test_util.hpp"

using namespace clickgo;
using namespace clickgo::ros2;
using namespace clickgo::ros2::test;

namespace {

std::string outputFile(const std::string& tag) {
  return "/tmp/clickgo_ros2_robot_test_" + tag + "_" + std::to_string(::getpid()) + ".log";
}

std::string readAndRemove(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::remove(path.c_str());
  return ss.str();
}

/// Runs the program with these arguments to its end (20 s at most): exit status and output.
std::pair<int, std::string> runToEnd(const std::vector<std::string>& args, const std::string& tag) {
  std::vector<std::string> argv{CLICKGO_ROS2_ROBOT_BIN};
  argv.insert(argv.end(), args.begin(), args.end());
  test_support::SpawnOptions so;
  so.stdout_file = outputFile(tag);
  so.quiet = true;  // stderr to the file too
  test_support::Child child = test_support::spawn(argv, so);
  const int code = child.waitExit(20.0);
  return {code, readAndRemove(so.stdout_file)};
}

}  // namespace

TEST(Ros2RobotProcess, ServesItsStreamsObeysCmdVelAndStopsOnSigterm) {
  const Ros2Options o = options(17, "process");
  const std::string out = outputFile("serve");
  test_support::SpawnOptions so;
  so.stdout_file = out;
  so.quiet = true;
  test_support::Child robot = test_support::spawn(
      {CLICKGO_ROS2_ROBOT_BIN, "--robot", kRobotFile, "--world", kWorldFile, "--domain",
       std::to_string(o.domain_id), "--namespace", o.namespace_, "--loopback"},
      so);
  ASSERT_GT(robot.pid, 0);

  Ros2Participant participant(o);
  Ros2Base base(participant);
  Ros2Lidar lidar(participant, {0.0, 0.0, 0.0});
  Ros2Camera camera(participant);
  ASSERT_TRUE(waitFor([&] { return base.odometryStats().samples >= 100; }, 30.0))
      << readAndRemove(out);
  // Generous bounds (two shared cores, other tests running): plausible, not exact.
  ASSERT_TRUE(waitFor([&] { return lidar.stats().samples >= 10; }, 30.0));
  std::optional<agent::CameraFrame> frame;
  ASSERT_TRUE(waitFor([&] { return (frame = camera.takeFrame()).has_value(); }, 30.0));
  EXPECT_EQ(frame->bgr.cols, 640);
  EXPECT_EQ(frame->bgr.rows, 480);
  ASSERT_TRUE(waitFor([&] { return camera.stats().samples >= 30; }, 30.0));
  const double odom_hz = base.odometryStats().rate_hz;
  const double scan_hz = lidar.stats().rate_hz;
  const double camera_hz = camera.stats().rate_hz;
  EXPECT_GT(odom_hz, 25.0);
  EXPECT_LT(odom_hz, 100.0);
  EXPECT_GT(scan_hz, 5.0);
  EXPECT_LT(scan_hz, 20.0);
  EXPECT_GT(camera_hz, 5.0);
  EXPECT_LT(camera_hz, 60.0);
  const auto first = base.latestOdometry();
  ASSERT_TRUE(first.has_value());
  EXPECT_NEAR(first->stamp_s, *base.odometryStats().last_local_s, 5.0);  // system clock
  EXPECT_NEAR(first->pose.x_m, 0.0, 1e-6);

  // A forward command moves its odometry forward; a stop stops it.
  ASSERT_TRUE(waitFor([&] { return base.matchedCommandReaders() >= 1; }));
  ASSERT_TRUE(waitFor(
      [&] {
        base.commandVelocity(0.3, 0.0);
        const auto now = base.latestOdometry();
        return now && now->pose.x_m > 0.15 && now->v_mps > 0.05;
      },
      30.0));
  EXPECT_NEAR(base.latestOdometry()->pose.y_m, 0.0, 0.05);
  base.commandVelocity(0.0, 0.0);
  ASSERT_TRUE(waitFor([&] { return std::fabs(base.latestOdometry()->v_mps) < 1e-3; }, 30.0));

  const double t0 = test_support::steadyNow();
  EXPECT_EQ(robot.signalAndWait(SIGTERM, 10.0), 0);
  const double stop_s = test_support::steadyNow() - t0;
  EXPECT_LT(stop_s, 5.0);
  const std::string log = readAndRemove(out);
  EXPECT_NE(log.find("serving"), std::string::npos) << log;
  EXPECT_NE(log.find("stopping"), std::string::npos) << log;
  EXPECT_EQ(log.find("received 0 velocity commands"), std::string::npos) << log;
  std::printf("odometry %.1f Hz, scans %.1f Hz, frames %.1f Hz; stopped in %.2f s\n", odom_hz,
              scan_hz, camera_hz, stop_s);
}

TEST(Ros2RobotProcess, SigintStopsItToo) {
  const Ros2Options o = options(18, "procint");
  test_support::SpawnOptions so;
  so.quiet = true;
  test_support::Child robot = test_support::spawn(
      {CLICKGO_ROS2_ROBOT_BIN, "--robot", kRobotFile, "--world", kWorldFile, "--domain",
       std::to_string(o.domain_id), "--namespace", o.namespace_, "--loopback"},
      so);
  Ros2Participant participant(o);
  Ros2Base base(participant);
  ASSERT_TRUE(waitFor([&] { return base.latestOdometry().has_value(); }, 30.0));
  EXPECT_EQ(robot.signalAndWait(SIGINT, 10.0), 0);
}

TEST(Ros2RobotProcess, BadArgumentsExitTwoNamingTheProblem) {
  const std::string domain = std::to_string(privateDomain(19));
  {
    const auto [code, text] = runToEnd(
        {"--robot", kRobotFile, "--world", "/nonexistent/world.yaml", "--domain", domain}, "w");
    EXPECT_EQ(code, 2) << text;
    EXPECT_NE(text.find("/nonexistent/world.yaml"), std::string::npos) << text;
  }
  {
    const auto [code, text] = runToEnd(
        {"--robot", "/nonexistent/robot.yaml", "--world", kWorldFile, "--domain", domain}, "r");
    EXPECT_EQ(code, 2) << text;
    EXPECT_NE(text.find("/nonexistent/robot.yaml"), std::string::npos) << text;
  }
  {
    const auto [code, text] =
        runToEnd({"--robot", kRobotFile, "--world", kWorldFile, "--domain", "999"}, "d");
    EXPECT_EQ(code, 2) << text;
    EXPECT_NE(text.find("domain id 999"), std::string::npos) << text;
  }
  {
    const auto [code, text] =
        runToEnd({"--robot", kRobotFile, "--world", kWorldFile, "--domain", "two"}, "dn");
    EXPECT_EQ(code, 2) << text;
    EXPECT_NE(text.find("--domain"), std::string::npos) << text;
  }
  {
    const auto [code, text] = runToEnd({"--robot", kRobotFile}, "mw");
    EXPECT_EQ(code, 2) << text;
    EXPECT_NE(text.find("--world"), std::string::npos) << text;
  }
  {
    const auto [code, text] = runToEnd(
        {"--robot", kRobotFile, "--world", kWorldFile, "--domain", domain, "--noise", "loud"}, "n");
    EXPECT_EQ(code, 2) << text;
    EXPECT_NE(text.find("loud"), std::string::npos) << text;
  }
  {
    const auto [code, text] = runToEnd({"--help"}, "h");
    EXPECT_EQ(code, 0) << text;
    EXPECT_NE(text.find("--robot"), std::string::npos) << text;
  }
}
