#pragma once
/// @file setup.hpp
/// @brief Internal: what the agent service is built from its options.

#include <memory>
#include <string>

#include "clickgo/agent/robot_driver.hpp"
#include "clickgo/cycle/control_cycle.hpp"
#include "clickgo/hardware/hardware_driver.hpp"
#include "clickgo/service/agent_options.hpp"
#include "clickgo/transport/node.hpp"

namespace clickgo::service::detail {

/// The simulator on the world file (throws ConfigError for a bad world).
std::unique_ptr<agent::RobotDriver> makeSimulator(const AgentOptions& o,
                                                  const core::RobotConfig& robot);
std::unique_ptr<agent::RobotDriver> makeHardware(hardware::HardwareParts parts,
                                                 const agent::Clock& wall);
/// The control cycle of the options and the robot file.
cycle::CycleConfig cycleConfig(const AgentOptions& o, const core::RobotConfig& robot);
transport::NodeOptions nodeOptions(const AgentOptions& o, const std::string& robot_id);

}  // namespace clickgo::service::detail
