#pragma once
// Helpers of the agent tests: options on a private domain, click pixels, waiting, processes.

#include <sys/types.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "clickgo/core/types.hpp"
#include "clickgo/service/agent_options.hpp"
#include "clickgo/transport/messages.hpp"
#include "process_util.hpp"

namespace clickgo::service::test {

/// A domain id and a robot id of this test process only.
int privateDomain();
std::string privateRobotId();

/// Agent options on the private domain, loopback only, the webot on open_space.
AgentOptions agentOptions(const std::string& world = "open_space");

/// Where the world point appears in the frame, computed with the shared core from the robot
/// description (what a console does), assuming the odometry frame starts at the world start.
std::optional<core::Pixel> pixelOf(const transport::RobotDescription& description,
                                   const transport::VideoFrame& frame,
                                   const Eigen::Vector2d& world_point_m,
                                   const core::Pose2D& world_start);

/// Polls pred every poll_s until true or timeout; returns seconds waited or -1 on timeout.
double waitUntil(const std::function<bool()>& pred, double timeout_s, double poll_s = 0.002);

using test_support::Child;
using test_support::fileExists;
using test_support::shmFilesOf;
using test_support::steadyNow;
/// A child process; stdout goes to stdout_file when given.
Child spawn(const std::vector<std::string>& argv, const std::string& stdout_file = {});

}  // namespace clickgo::service::test
