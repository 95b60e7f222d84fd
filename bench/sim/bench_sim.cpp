/// @file bench_sim.cpp
/// @brief Google Benchmark: simulator camera render per frame, lidar scan, physics step.

#include <benchmark/benchmark.h>

#include <string>

#include "clickgo/core/robot_config.hpp"
#include "clickgo/sim/simulator.hpp"

namespace {

const std::string kRes = CLICKGO_RESOURCE_DIR;

clickgo::sim::Simulator makeSim(const std::string& world, bool render) {
  clickgo::sim::SimOptions o;
  o.render_camera = render;
  return clickgo::sim::Simulator(clickgo::sim::loadWorld(kRes + "/worlds/" + world + ".yaml"),
                                 clickgo::core::loadRobotConfig(kRes + "/robots/webot.yaml"), o);
}

void BM_RenderFrame(benchmark::State& state, const std::string& world) {
  auto sim = makeSim(world, true);
  for (auto _ : state) {
    cv::Mat img = sim.renderNow();
    benchmark::DoNotOptimize(img.data);
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

/// Lidar: one 360-beam scan per iteration (the simulator samples it every 0.1 s of sim time,
/// so stepping 0.1 s = 20 physics sub-steps + 1 scan + 3 frame snapshots, no rendering).
void BM_StepWithScan(benchmark::State& state, const std::string& world) {
  auto sim = makeSim(world, false);
  sim.commandVelocity(0.0, 0.3);
  for (auto _ : state) {
    sim.step(0.1);
    auto scan = sim.takeScan();
    benchmark::DoNotOptimize(scan);
  }
  state.counters["x_realtime"] = benchmark::Counter(0.1 * static_cast<double>(state.iterations()),
                                                    benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK_CAPTURE(BM_RenderFrame, open_space, std::string("open_space"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderFrame, doorway, std::string("doorway"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderFrame, block, std::string("block"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderFrame, office, std::string("office"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_StepWithScan, open_space, std::string("open_space"))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StepWithScan, office, std::string("office"))->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
