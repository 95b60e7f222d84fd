#pragma once
/// @file ros2_rig.hpp
/// @brief clickgo-bench --via ros2: each trial's simulator served as a ROS 2 robot (stepped,
/// on its own participant) and driven through the agent's ROS 2 drivers (Ros2Base, Ros2Lidar,
/// Ros2Camera on another participant), in lockstep: a step waits until its odometry, scan
/// and camera frame have crossed the wire, a command until the robot has it. The whole
/// chain of a real ROS 2 robot but the network, deterministic and faster than real time.
/// No Fast DDS header here.

#include <string>

#include "clickgo/bench/runner.hpp"

namespace clickgo::bench {

struct Ros2RigOptions {
  int domain_id = 42;             ///< ROS 2 domain of the robot and the drivers
  std::string namespace_;         ///< empty: "clickgo_bench_<pid>"
  bool loopback_only = true;      ///< nothing leaves the machine
  double sample_timeout_s = 2.0;  ///< a sample not across by then is counted lost
  double discovery_timeout_s = 10.0;
};

/// @brief The rig factory of runTrial for the ROS 2 path. The rigs throw std::runtime_error
/// when the participants do not discover each other in discovery_timeout_s.
RigFactory ros2Rig(const Ros2RigOptions& options);

}  // namespace clickgo::bench
