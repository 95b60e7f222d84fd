/// @file suite.cpp
/// @brief clickgo-bench --suite: runs a family's generated worlds, its table and JSON.

#include "clickgo/bench/suite.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>

namespace clickgo::bench {
namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * (v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

/// The row a trial belongs to in the per-variant breakdown.
std::string variantOf(const GeneratedWorld& g) {
  std::string v = g.params.value("variant", g.family);
  if (g.params.contains("yields"))
    v += g.params["yields"].get<bool>() ? ", yielding" : ", walking on";
  return v;
}

FamilySummary summarizeTrials(const std::vector<const TrialResult*>& trials) {
  FamilySummary s;
  s.trials = static_cast<int>(trials.size());
  std::vector<double> cycles, cpu_cycles;
  for (const TrialResult* t : trials) {
    s.successes += t->success ? 1 : 0;
    s.contacts_robot_moving += t->contact_robot_moving ? 1 : 0;
    s.contacts_robot_still += t->contact_robot_still ? 1 : 0;
    cycles.insert(cycles.end(), t->cycle_times_s.begin(), t->cycle_times_s.end());
    cpu_cycles.insert(cpu_cycles.end(), t->cycle_cpu_times_s.begin(), t->cycle_cpu_times_s.end());
    if (t->final_state != "arrived")
      continue;
    ++s.arrived;
    s.mean_pos_err_m += t->posError();
    s.max_pos_err_m = std::max(s.max_pos_err_m, t->posError());
    s.mean_time_s += t->time_s;
    const double ratio = t->t_min_s > 0.0 ? t->time_s / t->t_min_s : 0.0;
    s.mean_time_over_t_min += ratio;
    s.max_time_over_t_min = std::max(s.max_time_over_t_min, ratio);
  }
  if (s.trials > 0)
    s.success_rate = static_cast<double>(s.successes) / s.trials;
  if (s.arrived > 0) {
    s.mean_pos_err_m /= s.arrived;
    s.mean_time_s /= s.arrived;
    s.mean_time_over_t_min /= s.arrived;
  }
  s.cycle_p99_ms = 1e3 * percentile(cycles, 0.99);
  s.cycle_cpu_p99_ms = 1e3 * percentile(cpu_cycles, 0.99);
  return s;
}

std::string row(const std::string& label, const FamilySummary& s) {
  std::ostringstream os;
  os << std::fixed << "  " << std::left << std::setw(24) << label << std::right << std::setw(4)
     << s.trials << "  " << std::setw(5) << std::setprecision(0) << 100.0 * s.success_rate << " %  "
     << std::setw(10) << s.contacts_robot_moving << "  " << std::setw(11) << s.contacts_robot_still
     << "  ";
  if (s.arrived > 0) {
    os << std::setw(6) << std::setprecision(1) << 100.0 * s.mean_pos_err_m << " / " << std::setw(5)
       << 100.0 * s.max_pos_err_m << " cm  " << std::setw(5) << std::setprecision(2)
       << s.mean_time_over_t_min << " (max " << s.max_time_over_t_min << ")";
  } else {
    os << "     (none arrived)";
  }
  os << "  " << s.arrived << " arrived\n";
  return os.str();
}

std::string noiseName(sim::NoiseKind k) {
  return k == sim::NoiseKind::ideal ? "ideal" : "realistic";
}

}  // namespace

FamilyRun runFamily(
    const std::string& family, const core::RobotConfig& robot, const RunOptions& options,
    int trials, int only_trial, const std::string& write_world_dir, const RigFactory& rig,
    const std::function<void(const GeneratedWorld&, const TrialResult&)>& progress) {
  FamilyRun run;
  run.family = family;
  if (!write_world_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(write_world_dir, ec);
    if (ec)
      throw std::runtime_error("cannot create " + write_world_dir + ": " + ec.message());
  }
  const int first = only_trial >= 0 ? only_trial : 0;
  const int last = only_trial >= 0 ? only_trial + 1 : trials;
  for (int i = first; i < last; ++i) {
    GeneratedWorld g = generateWorld(family, options.seed, i, robot);
    if (!write_world_dir.empty()) {
      const auto path =
          std::filesystem::path(write_world_dir) / generatedWorldFileName(family, options.seed, i);
      std::ofstream out(path);
      out << g.yaml;
      if (!out)
        throw std::runtime_error("cannot write " + path.string());
      g.world.file = path.string();
    }
    TrialResult r = runTrial(g.world, robot, options, i, rig);
    if (progress)
      progress(g, r);
    run.worlds.push_back(std::move(g));
    run.trials.push_back(std::move(r));
  }
  return run;
}

FamilySummary summarizeFamily(const FamilyRun& run) {
  std::vector<const TrialResult*> all;
  for (const auto& t : run.trials)
    all.push_back(&t);
  return summarizeTrials(all);
}

std::string rerunCommand(const std::string& family, const RunOptions& options, int index) {
  return "clickgo-bench --suite " + family + " --seed " + std::to_string(options.seed) +
         " --noise " + noiseName(options.noise) + " --only-trial " + std::to_string(index) +
         (options.give_way ? " --give-way" : "");
}

std::string familyTable(const FamilyRun& run, const FamilySummary& s, const RunOptions& options) {
  std::ostringstream os;
  os << "suite " << run.family << ": " << s.trials << " trials, seed " << options.seed << ", "
     << noiseName(options.noise) << " noise\n";
  os << "  " << std::left << std::setw(24) << "" << std::right
     << "   n  success  moved into  walked into  mean / max error    time / t_min\n";
  os << row("all", s);
  // A row per variant, in the order they first appear.
  std::vector<std::string> order;
  std::map<std::string, std::vector<const TrialResult*>> groups;
  for (std::size_t i = 0; i < run.trials.size(); ++i) {
    const std::string v = variantOf(run.worlds[i]);
    if (groups.count(v) == 0)
      order.push_back(v);
    groups[v].push_back(&run.trials[i]);
  }
  if (order.size() > 1) {
    std::sort(order.begin(), order.end());
    for (const auto& v : order)
      os << row(v, summarizeTrials(groups[v]));
  }
  os << "  (error and time / t_min over the trials that arrived; moved into: trials where the "
        "robot moved into something; walked into: a person walked into the robot at rest)\n";
  std::map<std::string, int> reasons;
  for (const auto& t : run.trials) {
    if (t.success)
      continue;
    std::string r = t.reason.substr(0, t.reason.find(';'));  // the first reason
    for (const char* detail : {" (t ", " at "}) {  // when, how fast: not part of the group
      const auto at = r.find(detail);
      if (at != std::string::npos)
        r = r.substr(0, at);
    }
    const auto colon = r.find(':', r.find(':') + 1);  // "failed: stuck: no progress ..."
    if (r.rfind("failed:", 0) == 0 && colon != std::string::npos)
      r = r.substr(0, colon);
    ++reasons[r];
  }
  for (const auto& [r, n] : reasons)
    os << "  failed " << n << "x: " << r << "\n";
  int shown = 0;
  for (std::size_t i = 0; i < run.trials.size() && shown < 5; ++i) {
    if (run.trials[i].success)
      continue;
    if (shown++ == 0)
      os << "  re-run a failed trial (add --write-world DIR to get its world file, then replay "
            "it with --world DIR/FILE and the same --seed, --noise and --only-trial):\n";
    os << "    trial " << run.worlds[i].index << ": "
       << rerunCommand(run.family, options, run.worlds[i].index) << "   # " << run.trials[i].reason
       << "\n";
  }
  return os.str();
}

nlohmann::json familyJson(const FamilyRun& run, const FamilySummary& s, const RunOptions& options,
                          const std::string& robot_file) {
  nlohmann::json j;
  j["suite"] = run.family;
  j["robot_file"] = robot_file;
  j["noise"] = noiseName(options.noise);
  j["seed"] = options.seed;
  j["control_period_s"] = options.control_period_s;
  j["via"] = options.via;
  nlohmann::json arr = nlohmann::json::array();
  for (std::size_t i = 0; i < run.trials.size(); ++i) {
    const GeneratedWorld& g = run.worlds[i];
    nlohmann::json t = trialJson(run.trials[i]);
    t["index"] = g.index;
    t["world"] = g.world.name;
    t["world_file"] = generatedWorldFileName(g.family, g.seed, g.index);
    t["world_params"] = g.params;
    t["world_draws"] = g.attempts;
    t["goal"] = {{"x_m", g.world.goal.x_m}, {"y_m", g.world.goal.y_m}};
    t["rerun"] = rerunCommand(run.family, options, g.index);
    arr.push_back(t);
  }
  j["trials"] = arr;
  j["summary"] = {{"trials", s.trials},
                  {"success_rate", s.success_rate},
                  {"arrived", s.arrived},
                  {"contacts_robot_moving", s.contacts_robot_moving},
                  {"contacts_robot_still", s.contacts_robot_still},
                  {"mean_pos_err_m", s.mean_pos_err_m},
                  {"max_pos_err_m", s.max_pos_err_m},
                  {"mean_time_s", s.mean_time_s},
                  {"mean_time_over_t_min", s.mean_time_over_t_min},
                  {"max_time_over_t_min", s.max_time_over_t_min},
                  {"control_cycle_p99_ms", s.cycle_p99_ms},
                  {"control_cycle_cpu_p99_ms", s.cycle_cpu_p99_ms}};
  return j;
}

}  // namespace clickgo::bench
