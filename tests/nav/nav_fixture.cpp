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
      loop(simulator, robot, simulator.clock(), simulator.clock(),
           cycle::CycleConfig{ControllerConfig{}, cycle::safetyConfigFor(robot), 0.05}),
      controller(loop.controller()) {
  loop.supervisor().setLink(core::LinkState::up);
}

VelocityCommand SimRig::cycle(double dt_s, std::optional<VelocityCommand> drive) {
  simulator.step(dt_s);
  const cycle::Sensed& in = loop.sense();
  if (in.frame)
    last_frame = *in.frame;
  const cycle::CycleOutput& out = loop.act(true);  // every cycle is a navigation tick
  if (drive)
    simulator.commandVelocity(drive->v_mps, drive->w_radps);
  return out.nav;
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
