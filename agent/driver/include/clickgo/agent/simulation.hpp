#pragma once
/// @file simulation.hpp
/// @brief What only a simulator has: its own clock that the caller steps, and ground truth.
/// The agent drives any RobotDriver; when the driver is a simulator it also steps it and
/// logs `sim_truth` through this interface.

#include <optional>

#include "clickgo/agent/clock.hpp"
#include "clickgo/core/types.hpp"

namespace clickgo::agent {

class SimulationControl {
 public:
  virtual ~SimulationControl() = default;
  /// @brief Advances simulated time by dt_s (physics, sensors, camera).
  virtual void step(double dt_s) = 0;
  /// @brief The simulated clock (stamps of every sample the simulator gives).
  virtual const Clock& clock() const = 0;
  virtual double time_s() const = 0;
  /// @brief The robot's true pose in the world frame.
  virtual core::Pose2D truePose() const = 0;
  virtual bool collided() const = 0;
  /// @brief Where a world point appears in the true camera now (tests: where to click).
  virtual std::optional<core::Pixel> truePixelOf(const Eigen::Vector2d& world_point_m) const = 0;
};

}  // namespace clickgo::agent
