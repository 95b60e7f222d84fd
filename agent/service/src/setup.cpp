#include "setup.hpp"

#include "clickgo/sim/simulator.hpp"
#include "clickgo/sim/world.hpp"

namespace clickgo::service::detail {

std::unique_ptr<agent::RobotDriver> makeSimulator(const AgentOptions& o,
                                                  const core::RobotConfig& robot) {
  sim::SimOptions s;
  s.noise = sim::parseNoiseKind(o.sim_noise);
  s.seed = o.sim_seed;
  return std::make_unique<sim::Simulator>(sim::loadWorld(o.world_file), robot, s);
}

std::unique_ptr<agent::RobotDriver> makeHardware(hardware::HardwareParts parts,
                                                 const agent::Clock& wall) {
  return std::make_unique<hardware::HardwareDriver>(std::move(parts), wall);
}

cycle::CycleConfig cycleConfig(const AgentOptions& o, const core::RobotConfig& robot) {
  cycle::CycleConfig c;
  c.controller.navigator_ini = o.navigator_ini;
  c.safety = cycle::safetyConfigFor(robot);
  return c;
}

transport::NodeOptions nodeOptions(const AgentOptions& o, const std::string& robot_id) {
  transport::NodeOptions n;
  n.domain_id = o.domain_id;
  n.robot_id = robot_id;
  n.participant_name = "clickgo-agent-" + robot_id;
  n.security_dir = o.security_dir;
  n.loopback_only = o.loopback_only;
  n.lease_duration_s = o.participant_lease_s;
  if (!o.link_file.empty()) {
    n.link = transport::loadLinkProfile(o.link_file);  // core::ConfigError: exit 2
  }
  return n;
}

}  // namespace clickgo::service::detail
