/// @file main.cpp
/// @brief clickgo-bench (SPEC §2): the paper's experiments in the simulator.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "clickgo/bench/ros2_rig.hpp"
#include "clickgo/bench/runner.hpp"
#include "clickgo/core/robot_config.hpp"
#include "clickgo/sim/world.hpp"

int main(int argc, char** argv) {
  using namespace clickgo;
  CLI::App app{"clickgo-bench: ClickGo on the paper's experiments, in the simulator"};
  std::string world_file, scenario,
      robot_file = std::string(CLICKGO_RESOURCES) + "/robots/webot.yaml";
  std::string noise = "ideal", json_out;
  int trials = 10;
  std::uint64_t seed = 1;
  auto* w = app.add_option("--world", world_file, "world file (YAML)");
  auto* s = app.add_option("--scenario", scenario, "world name in resources/worlds/");
  w->excludes(s);
  s->excludes(w);
  app.add_option("--robot", robot_file, "robot file")->capture_default_str();
  app.add_option("--trials", trials, "number of trials")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--seed", seed, "random seed")->capture_default_str();
  app.add_option("--noise", noise, "ideal | realistic")
      ->check(CLI::IsMember({"ideal", "realistic"}))
      ->capture_default_str();
  app.add_option("--json", json_out, "write the JSON report to this file");
  std::string nav_config;
  app.add_option("--nav-config", nav_config, "navigator ini (default resources/nav/reactive.ini)");
  bool direct_goal = false;
  bool table = false;
  app.add_flag("--table", table,
               "also print one row per trial in the paper's format (x, y cm, f rad, t s), "
               "the paper's rows beside them on its worlds");
  app.add_flag("--direct-goal", direct_goal,
               "give the world's goal on the floor instead of a simulated click");
  std::string via = "direct";
  app.add_option("--via", via,
                 "direct: the simulator is the agent's driver; ros2: the simulator served as a "
                 "ROS 2 robot, driven through the agent's ROS 2 drivers (loopback, lockstep)")
      ->check(CLI::IsMember({"direct", "ros2"}))
      ->capture_default_str();
  bench::Ros2RigOptions ros2;
  app.add_option("--ros2-domain", ros2.domain_id, "ROS 2 domain of --via ros2")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (world_file.empty() && scenario.empty()) {
    std::cerr << "clickgo-bench: one of --world FILE or --scenario NAME is required\n";
    return 2;
  }
  if (!scenario.empty())
    world_file = std::string(CLICKGO_RESOURCES) + "/worlds/" + scenario + ".yaml";
  spdlog::set_level(spdlog::level::warn);
  try {
    const core::RobotConfig robot = core::loadRobotConfig(robot_file);
    const sim::World world = sim::loadWorld(world_file);
    bench::RunOptions options;
    options.noise = sim::parseNoiseKind(noise);
    options.seed = seed;
    options.operator_click = !direct_goal;
    options.navigator_ini = nav_config;
    options.via = via;
    const bench::RigFactory rig = via == "ros2" ? bench::ros2Rig(ros2) : bench::RigFactory{};
    std::vector<bench::TrialResult> results;
    for (int i = 0; i < trials; ++i) {
      results.push_back(bench::runTrial(world, robot, options, i, rig));
      const auto& r = results.back();
      std::cerr << "\r[" << (i + 1) << "/" << trials << "] " << world.name << ": "
                << (r.success ? "ok" : r.reason) << ", err " << r.posError() * 100 << " cm, t "
                << r.time_s << " s" << std::string(8, ' ') << std::flush;
    }
    std::cerr << "\n";
    const bench::Summary summary = bench::summarize(world, robot, results);
    std::cout << bench::humanTable(world, summary);
    if (table)
      std::cout << "\n" << bench::paperStyleTable(world, results);
    if (!json_out.empty()) {
      std::ofstream out(json_out);
      if (!out) {
        std::cerr << "clickgo-bench: cannot write " << json_out << "\n";
        return 2;
      }
      out << bench::toJson(world, robot_file, options, results, summary).dump(2) << "\n";
    }
    return 0;
  } catch (const core::ConfigError& e) {
    std::cerr << "clickgo-bench: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "clickgo-bench: " << e.what() << "\n";
    return 2;
  }
}
