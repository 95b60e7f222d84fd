/// @file paper.cpp
/// @brief The paper's tables 2, 4 and 6 (designed algorithm), and figures computed from them.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "clickgo/bench/runner.hpp"

namespace clickgo::bench {

namespace {

struct Row {
  double x_cm, y_cm, f_rad, t_s;
};

// Table 2: open space, designed algorithm control (x, y in cm, f in rad, t in s).
const std::vector<Row> kTable2 = {{2.8, 11.8, -0.38, 8.7}, {1.5, 5.4, -0.06, 8.9},
                                  {-2.4, -12, -0.35, 7.7}, {-3.8, -2.7, -0.27, 8.1},
                                  {-3.5, 4.6, -0.38, 6.8}, {0.1, 3.7, -0.22, 8.9},
                                  {9.5, 1.9, -0.18, 7.9},  {-1.8, -13.3, 0.11, 9.3},
                                  {-10, -9.5, 0.05, 8.1},  {0.3, 2.7, 0.23, 8.6}};
// Table 4: doorway (no angle measured).
const std::vector<Row> kTable4 = {{-0.41, -0.7, NAN, 10.8}, {8.9, -7.1, NAN, 8.8},
                                  {-2.2, -1.1, NAN, 10.4},  {3.1, -6.4, NAN, 9.0},
                                  {-14.3, 7.8, NAN, 8.9},   {-2.2, 1.1, NAN, 9.5},
                                  {-8.2, -9.8, NAN, 9.3},   {-9.6, -9.6, NAN, 9.5},
                                  {-0.3, 6.9, NAN, 7.0},    {-2.9, -3.2, NAN, 8.2}};
// Table 6: block (no angle measured).
const std::vector<Row> kTable6 = {{-4.0, 5.4, NAN, 17.7},  {-2.7, -5.7, NAN, 18.9},
                                  {-3.6, -1.7, NAN, 10.9}, {-6.4, -1.2, NAN, 11.5},
                                  {3.0, 3.7, NAN, 8.9},    {5.3, -10.1, NAN, 9.2},
                                  {-3.7, 0.0, NAN, 10.5},  {-3.2, 3.6, NAN, 10.1},
                                  {-0.2, 9.8, NAN, 13.3},  {0.9, 8.1, NAN, 13.0}};

const std::vector<Row>* tableOf(const std::string& world_name, std::string* name) {
  if (world_name == "open_space") {
    *name = "Table 2";
    return &kTable2;
  }
  if (world_name == "doorway") {
    *name = "Table 4";
    return &kTable4;
  }
  if (world_name == "block") {
    *name = "Table 6";
    return &kTable6;
  }
  return nullptr;
}

std::string cell(double v, const char* format) {
  if (std::isnan(v))
    return "—";
  char buf[32];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

PaperFigures figuresOf(const std::string& name, const std::vector<Row>& rows) {
  PaperFigures f;
  f.table = name;
  double sum_err = 0.0, sum_f = 0.0, sum_t = 0.0;
  bool has_f = true;
  for (const Row& r : rows) {
    const double e = std::hypot(r.x_cm, r.y_cm) / 100.0;
    sum_err += e;
    f.max_pos_err_m = std::max(f.max_pos_err_m, e);
    if (std::isnan(r.f_rad))
      has_f = false;
    sum_f += std::abs(r.f_rad);
    sum_t += r.t_s;
  }
  const double n = static_cast<double>(rows.size());
  f.mean_pos_err_m = sum_err / n;
  if (has_f)
    f.mean_abs_f_rad = sum_f / n;
  f.mean_time_s = sum_t / n;
  return f;
}

}  // namespace

std::optional<PaperFigures> paperFigures(const std::string& world_name) {
  std::string name;
  const std::vector<Row>* rows = tableOf(world_name, &name);
  if (rows == nullptr)
    return std::nullopt;
  return figuresOf(name, *rows);
}

std::string paperStyleTable(const sim::World& world, const std::vector<TrialResult>& trials) {
  std::string name;
  const std::vector<Row>* paper = tableOf(world.name, &name);
  std::string out = "| # | x, cm | y, cm | f, rad | t, sec |";
  out += paper ? " paper (" + name + "): x, cm | y, cm | f, rad | t, sec |\n" : "\n";
  out += paper ? "|---|---|---|---|---|---|---|---|---|\n" : "|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const TrialResult& r = trials[i];
    const std::string t = r.success ? cell(r.time_s, "%.1f") : "failed: " + r.reason;
    out += "| " + std::to_string(i + 1) + " | " + cell(100.0 * r.dx_m, "%.1f") + " | " +
           cell(100.0 * r.dy_m, "%.1f") + " | " + cell(r.dyaw_rad, "%.3f") + " | " + t + " |";
    if (paper && i < paper->size()) {
      const Row& p = (*paper)[i];
      out += " " + cell(p.x_cm, "%.1f") + " | " + cell(p.y_cm, "%.1f") + " | " +
             cell(p.f_rad, "%.2f") + " | " + cell(p.t_s, "%.1f") + " |";
    } else if (paper) {
      out += " | | | |";
    }
    out += "\n";
  }
  return out;
}

}  // namespace clickgo::bench
