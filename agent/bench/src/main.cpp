/// @file main.cpp
/// @brief clickgo-bench: the paper's experiments in the simulator, and suites of
/// generated worlds (--suite).

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "clickgo/bench/ros2_rig.hpp"
#include "clickgo/bench/runner.hpp"
#include "clickgo/bench/suite.hpp"
#include "clickgo/core/resources.hpp"
#include "clickgo/core/robot_config.hpp"
#include "clickgo/core/version.hpp"
#include "clickgo/sim/world.hpp"

int main(int argc, char** argv) {
  using namespace clickgo;
  CLI::App app{"clickgo-bench: ClickGo on the paper's experiments, in the simulator"};
  app.set_version_flag("--version", clickgo::core::versionLine("clickgo-bench"));
  std::string world_file, scenario,
      robot_file = clickgo::core::resourcePath("robots/webot.yaml");
  std::string noise = "ideal", json_out;
  int trials = 10;
  std::uint64_t seed = 1;
  std::string suite, write_world;
  int only_trial = -1;
  auto* w = app.add_option("--world", world_file, "world file (YAML)");
  auto* s = app.add_option("--scenario", scenario, "world name in resources/worlds/");
  std::vector<std::string> suite_names = bench::suiteFamilies();
  suite_names.push_back("all");
  auto* su = app.add_option("--suite", suite,
                            "generated worlds, one per trial, drawn from the seed: doors | "
                            "people | clutter | all (a table per family)")
                 ->check(CLI::IsMember(suite_names));
  w->excludes(s)->excludes(su);
  s->excludes(w)->excludes(su);
  su->excludes(w)->excludes(s);
  app.add_option("--only-trial", only_trial,
                 "run only trial K (its world in a suite, its noise draw in any case), to "
                 "reproduce one trial of a longer run")
      ->check(CLI::Range(0, 1000000));
  app.add_option("--write-world", write_world,
                 "with --suite: write each trial's world file to this directory (replay one "
                 "with --world FILE --only-trial K)");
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
  bool give_way = false;
  app.add_flag("--give-way", give_way,
               "the robot gets out of the way of people who keep walking (experimental, off "
               "by default: see docs/FIGURES.md, \"Giving way\")");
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
  if (world_file.empty() && scenario.empty() && suite.empty()) {
    std::cerr << "clickgo-bench: one of --world FILE, --scenario NAME or --suite NAME is "
                 "required\n";
    return 2;
  }
  if (!write_world.empty() && suite.empty()) {
    std::cerr << "clickgo-bench: --write-world needs --suite (the other worlds are files)\n";
    return 2;
  }
  if (!scenario.empty())
    world_file = clickgo::core::resourcePath("worlds/" + scenario + ".yaml");
  spdlog::set_level(spdlog::level::warn);
  try {
    const core::RobotConfig robot = core::loadRobotConfig(robot_file);
    bench::RunOptions options;
    options.noise = sim::parseNoiseKind(noise);
    options.seed = seed;
    options.operator_click = !direct_goal;
    options.give_way = give_way;
    options.navigator_ini = nav_config;
    options.via = via;
    const bench::RigFactory rig = via == "ros2" ? bench::ros2Rig(ros2) : bench::RigFactory{};
    if (!suite.empty()) {
      const std::vector<std::string> families =
          suite == "all" ? bench::suiteFamilies() : std::vector<std::string>{suite};
      nlohmann::json all = nlohmann::json::array();
      for (const std::string& family : families) {
        int done = 0;
        const int total = only_trial >= 0 ? 1 : trials;
        const bench::FamilyRun run = bench::runFamily(
            family, robot, options, trials, only_trial, write_world, rig,
            [&](const bench::GeneratedWorld& g, const bench::TrialResult& r) {
              std::cerr << "\r[" << ++done << "/" << total << "] " << g.world.name << ": "
                        << (r.success ? "ok" : r.reason) << ", err " << r.posError() * 100
                        << " cm, t " << r.time_s << " s" << std::string(8, ' ') << std::flush;
            });
        std::cerr << "\n";
        const bench::FamilySummary summary = bench::summarizeFamily(run);
        std::cout << bench::familyTable(run, summary, options) << std::flush;
        all.push_back(bench::familyJson(run, summary, options, robot_file));
      }
      if (!json_out.empty()) {
        std::ofstream out(json_out);
        out << (all.size() == 1 ? all[0] : nlohmann::json{{"suites", all}}).dump(2) << "\n";
        if (!out) {
          std::cerr << "clickgo-bench: cannot write " << json_out << "\n";
          return 2;
        }
      }
      return 0;
    }
    const sim::World world = sim::loadWorld(world_file);
    std::vector<bench::TrialResult> results;
    const int first = only_trial >= 0 ? only_trial : 0;
    const int end = only_trial >= 0 ? only_trial + 1 : trials;
    for (int i = first; i < end; ++i) {
      results.push_back(bench::runTrial(world, robot, options, i, rig));
      const auto& r = results.back();
      std::cerr << "\r[" << (i - first + 1) << "/" << (end - first) << "] " << world.name << ": "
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
