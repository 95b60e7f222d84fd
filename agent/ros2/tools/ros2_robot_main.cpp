/// @file ros2_robot_main.cpp
/// @brief clickgo-ros2-robot: the simulator served as a ROS 2 robot (see sim_robot.hpp).
/// Exit codes: 0 after SIGINT/SIGTERM (and for --help), 2 on a bad argument or a
/// configuration error (the message on stderr names it).

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <exception>
#include <string>

#include "clickgo/core/robot_config.hpp"
#include "clickgo/core/version.hpp"
#include "clickgo/ros2/sim_robot.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void onSignal(int /*sig*/) {
  g_stop = 1;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"clickgo-ros2-robot: the ClickGo simulator served as a ROS 2 robot"};
  app.set_version_flag("--version", clickgo::core::versionLine("clickgo-ros2-robot"));
  clickgo::ros2::Ros2SimRobotOptions o;
  o.ros2.participant_name = "clickgo_ros2_robot";
  app.add_option("--robot", o.robot_file, "robot file")->required();
  app.add_option("--world", o.world_file, "world file")->required();
  app.add_option("--domain", o.ros2.domain_id, "ROS 2 domain id (0..232)");
  app.add_option("--namespace", o.ros2.namespace_, "ROS 2 namespace");
  app.add_flag("--loopback", o.ros2.loopback_only, "UDP on 127.0.0.1 only (plus shared memory)");
  std::string noise = "ideal";
  app.add_option("--noise", noise, "simulator noise: ideal or realistic");
  app.add_option("--seed", o.sim.seed, "simulator seed (draws the noise)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the help or the error
    return code == 0 ? 0 : 2;
  }
  try {
    o.sim.noise = clickgo::sim::parseNoiseKind(noise);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "clickgo-ros2-robot: --noise: %s\n", e.what());
    return 2;
  }

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    clickgo::ros2::Ros2SimRobot robot(o);
    std::fprintf(stderr, "clickgo-ros2-robot: serving %s on ROS 2 domain %d, namespace '%s'\n",
                 robot.robot().name.c_str(), o.ros2.domain_id, o.ros2.namespace_.c_str());
    while (g_stop == 0) {
      ::usleep(50 * 1000);
    }
    const auto c = robot.counts();
    std::fprintf(stderr,
                 "clickgo-ros2-robot: stopping (published %llu odometry, %llu scans, %llu frames; "
                 "received %llu velocity commands)\n",
                 static_cast<unsigned long long>(c.odometry),
                 static_cast<unsigned long long>(c.scans),
                 static_cast<unsigned long long>(c.frames),
                 static_cast<unsigned long long>(c.velocity_commands));
  } catch (const clickgo::core::ConfigError& e) {
    std::fprintf(stderr, "clickgo-ros2-robot: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "clickgo-ros2-robot: %s\n", e.what());
    return 2;
  }
  return 0;
}
