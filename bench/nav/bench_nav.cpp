/// @file bench_nav.cpp
/// @brief Cost of the localizer's scan matching (MRPT ICP, 360 beams) and pose lookups.

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "clickgo/nav/localizer.hpp"
#include "clickgo/nav/pose_history.hpp"

namespace {

using namespace clickgo;

/// A 360-beam scan of a 6 x 5 m room seen from `pose` (room corners at (-2,-2.5),(4,2.5)).
agent::LidarScan roomScan(const core::Pose2D& pose, double stamp_s, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.01);
  agent::LidarScan s;
  s.stamp_s = stamp_s;
  s.angle_min_rad = -core::kPi;
  s.angle_increment_rad = 2 * core::kPi / 360;
  s.range_max_m = 6.0;
  for (int i = 0; i < 360; ++i) {
    const double a = pose.yaw_rad + s.angle_min_rad + i * s.angle_increment_rad;
    const double c = std::cos(a), sn = std::sin(a);
    double r = 1e9;
    if (c > 1e-9)
      r = std::min(r, (4.0 - pose.x_m) / c);
    if (c < -1e-9)
      r = std::min(r, (-2.0 - pose.x_m) / c);
    if (sn > 1e-9)
      r = std::min(r, (2.5 - pose.y_m) / sn);
    if (sn < -1e-9)
      r = std::min(r, (-2.5 - pose.y_m) / sn);
    s.ranges_m.push_back(static_cast<float>(std::min(r, 5.9) + noise(rng)));
  }
  return s;
}

void BM_LocalizerScanMatch360(benchmark::State& state) {
  std::mt19937 rng(1);
  nav::Localizer loc;
  double t = 0.0;
  core::Pose2D truth;
  agent::OdometrySample o;
  loc.onOdometry(o);
  loc.onScan(roomScan(truth, 0.0, rng));
  for (auto _ : state) {
    state.PauseTiming();
    t += 0.1;
    truth.x_m = std::fmod(t * 0.3, 0.8);  // stays within one keyframe's range
    o.stamp_s = t;
    o.pose = {truth.x_m * 1.01, 0.0, 0.0};
    loc.onOdometry(o);
    const agent::LidarScan scan = roomScan(truth, t, rng);
    state.ResumeTiming();
    loc.onScan(scan);
  }
  state.counters["matched"] = static_cast<double>(loc.stats().matched);
}
BENCHMARK(BM_LocalizerScanMatch360)->Unit(benchmark::kMicrosecond);

void BM_PoseHistoryLookup(benchmark::State& state) {
  nav::PoseHistory h(10.0);
  for (int i = 0; i < 1000; ++i)
    h.add(i * 0.01, {i * 0.001, 0.0, i * 0.0001});
  double t = 0.0;
  for (auto _ : state) {
    t = std::fmod(t + 0.0037, 9.9);
    benchmark::DoNotOptimize(h.at(t));
  }
}
BENCHMARK(BM_PoseHistoryLookup);

}  // namespace

BENCHMARK_MAIN();
