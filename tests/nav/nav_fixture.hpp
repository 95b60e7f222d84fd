#pragma once
/// @file nav_fixture.hpp
/// @brief Simulator + Controller wired together for the navigation tests.

#include <memory>
#include <optional>
#include <string>

#include "clickgo/core/robot_config.hpp"
#include "clickgo/cycle/control_cycle.hpp"
#include "clickgo/nav/controller.hpp"
#include "clickgo/sim/simulator.hpp"
#include "clickgo/sim/world.hpp"

namespace clickgo::nav::test {

std::string resource(const std::string& relative);
core::RobotConfig webot();
sim::World world(const std::string& name);  ///< resources/worlds/NAME.yaml (or test/NAME)

/// The robot's control cycle (navigation and safety) on a simulator, as the agent runs it,
/// on the simulator's clock; the link is up (the test is the operator).
struct SimRig {
  SimRig(const sim::World& w, sim::NoiseKind noise = sim::NoiseKind::ideal, std::uint64_t seed = 1,
         bool render = false);
  /// One control period: step the sim, one control cycle. Returns the navigator's command;
  /// when drive is set, that command goes to the robot instead of the cycle's.
  VelocityCommand cycle(double dt_s = 0.05, std::optional<VelocityCommand> drive = {});
  /// Runs until the state is final (arrived, failed, cancelled) or the time passes.
  NavState runUntilDone(double max_s);
  /// Last frame fed to the controller.
  std::optional<agent::CameraFrame> last_frame;

  core::RobotConfig robot;
  sim::World world_def;
  sim::Simulator simulator;
  cycle::ControlCycle loop;
  Controller& controller;  ///< loop's
};

}  // namespace clickgo::nav::test
