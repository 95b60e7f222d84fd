#pragma once
/// @file validation.hpp
/// @brief Checks of incoming console messages before anything acts on them.

#include <string>

#include "clickgo/core/robot_config.hpp"
#include "clickgo/transport/messages.hpp"

namespace clickgo::service {

/// @brief Refusal code for malformed messages (non-finite or out-of-range values).
constexpr const char* kInvalidMessage = "invalid_message";

/// @brief Outcome of a check: ok, or a refusal code and a reason in words.
struct Validation {
  bool ok = true;
  std::string code;    ///< kInvalidMessage, "unknown_goal", ...
  std::string reason;  ///< for the operator and the log
  static Validation refuse(std::string code, std::string reason) {
    return {false, std::move(code), std::move(reason)};
  }
};

/// @brief Plausibility bounds of joystick commands: beyond them a command is refused; within
/// them it is limited to the robot's limits by the governor.
constexpr double kMaxCommandSpeedMps = 5.0;
constexpr double kMaxCommandTurnRadps = 10.0;

/// @brief Finite stamp, pixel and heading; goal id > 0.
Validation validateGoal(const transport::CmdGoal& goal);
/// @brief Finite stamp and velocities within the plausibility bounds.
Validation validateVelocity(const transport::CmdVelocity& cmd);
/// @brief Known command; set_mode with "click" or "joystick"; set_joints with known joint
/// names and finite values.
Validation validateControl(const transport::CmdControl& cmd, const core::RobotConfig& robot);

}  // namespace clickgo::service
