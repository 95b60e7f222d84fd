#include "nav_fixture.hpp"

#include <filesystem>

namespace clickgo::nav::test {

std::string resource(const std::string& relative) {
  return std::string(CLICKGO_TEST_RESOURCES) + "/" + relative;
}

core::RobotConfig webot() {
  return core::loadRobotConfig(resource("robots/webot.yaml"));
}

sim::World world(const std::string& name) {
  const std::string main = resource("worlds/" + name + ".yaml");
  if (std::filesystem::exists(main))
    return sim::loadWorld(main);
  return sim::loadWorld(resource("worlds/test/" + name + ".yaml"));
}

namespace {
sim::SimOptions options(sim::NoiseKind noise, std::uint64_t seed, bool render) {
  sim::SimOptions o;
  o.noise = noise;
  o.seed = seed;
  o.render_camera = render;
  return o;
}
}  // namespace

SimRig::SimRig(const sim::World& w, sim::NoiseKind noise, std::uint64_t seed, bool render)
    : robot(webot()),
      world_def(w),
      simulator(w, robot, options(noise, seed, render)),
      controller(simulator.clock(), robot, ControllerConfig{}) {}

VelocityCommand SimRig::cycle(double dt_s, std::optional<VelocityCommand> drive) {
  simulator.step(dt_s);
  if (auto o = simulator.latestOdometry())
    controller.onOdometry(*o);
  if (auto s = simulator.takeScan())
    controller.onScan(*s);
  if (auto f = simulator.takeFrame()) {
    controller.onFrame(*f);
    last_frame = *f;
  }
  const VelocityCommand cmd = controller.tick();
  const VelocityCommand out = drive ? *drive : cmd;
  simulator.commandVelocity(out.v_mps, out.w_radps);
  return cmd;
}

NavState SimRig::runUntilDone(double max_s) {
  const double end = simulator.time_s() + max_s;
  while (simulator.time_s() < end) {
    cycle();
    const NavState s = controller.status().state;
    if (s == NavState::arrived || s == NavState::failed || s == NavState::cancelled)
      return s;
  }
  return controller.status().state;
}

}  // namespace clickgo::nav::test
