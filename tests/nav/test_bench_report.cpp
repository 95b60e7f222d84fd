// clickgo-bench's per-trial table in the paper's format (--table).
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "clickgo/bench/runner.hpp"

namespace clickgo::bench {
namespace {

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    out.push_back(line);
  }
  return out;
}

TrialResult result(double dx_m, double dy_m, double dyaw_rad, double time_s, bool ok) {
  TrialResult r;
  r.dx_m = dx_m;
  r.dy_m = dy_m;
  r.dyaw_rad = dyaw_rad;
  r.time_s = time_s;
  r.success = ok;
  r.reason = ok ? "" : "timeout";
  return r;
}

TEST(BenchReport, PaperStyleRowsWithThePapersRowsBeside) {
  sim::World world;
  world.name = "open_space";
  const auto table = lines(paperStyleTable(
      world, {result(0.031, -0.012, 0.004, 6.04, true), result(-0.02, 0.0, 0.0, 60.0, false)}));
  ASSERT_EQ(table.size(), 4u);  // header, separator, two trials
  EXPECT_NE(table[0].find("paper (Table 2)"), std::string::npos);
  EXPECT_EQ(table[2], "| 1 | 3.1 | -1.2 | 0.004 | 6.0 | 2.8 | 11.8 | -0.38 | 8.7 |");
  EXPECT_EQ(table[3], "| 2 | -2.0 | 0.0 | 0.000 | failed: timeout | 1.5 | 5.4 | -0.06 | 8.9 |");
  // Every row has as many cells as the header.
  const auto cells = [](const std::string& s) { return std::count(s.begin(), s.end(), '|'); };
  for (const auto& l : table) {
    EXPECT_EQ(cells(l), cells(table[0])) << l;
  }
}

TEST(BenchReport, DoorwayHasNoAngleInThePaperAndOtherWorldsNoPaperColumns) {
  sim::World world;
  world.name = "doorway";
  auto table = lines(paperStyleTable(world, {result(0.0, 0.0, 0.0, 9.0, true)}));
  ASSERT_EQ(table.size(), 3u);
  EXPECT_EQ(table[2], "| 1 | 0.0 | 0.0 | 0.000 | 9.0 | -0.4 | -0.7 | — | 10.8 |");
  world.name = "office";
  table = lines(paperStyleTable(world, {result(0.0, 0.0, 0.0, 9.0, true)}));
  EXPECT_EQ(table[0], "| # | x, cm | y, cm | f, rad | t, sec |");
  EXPECT_EQ(table[2], "| 1 | 0.0 | 0.0 | 0.000 | 9.0 |");
}

}  // namespace
}  // namespace clickgo::bench
