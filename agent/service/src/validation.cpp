#include "clickgo/service/validation.hpp"

#include <cmath>

namespace clickgo::service {

Validation validateGoal(const transport::CmdGoal& goal) {
  if (!std::isfinite(goal.stamp_s)) {
    return Validation::refuse(kInvalidMessage, "goal stamp is not a finite number");
  }
  if (!std::isfinite(goal.u_px) || !std::isfinite(goal.v_px)) {
    return Validation::refuse(kInvalidMessage, "goal pixel is not finite");
  }
  if (goal.has_heading && !std::isfinite(goal.heading_rad)) {
    return Validation::refuse(kInvalidMessage, "goal heading is not finite");
  }
  if (goal.goal_id == 0) {
    return Validation::refuse("unknown_goal", "goal id 0 is not a valid id");
  }
  return {};
}

Validation validateVelocity(const transport::CmdVelocity& cmd) {
  if (!std::isfinite(cmd.stamp_s) || !std::isfinite(cmd.v_mps) || !std::isfinite(cmd.w_radps)) {
    return Validation::refuse(kInvalidMessage, "velocity command has a non-finite value");
  }
  if (std::abs(cmd.v_mps) > kMaxCommandSpeedMps || std::abs(cmd.w_radps) > kMaxCommandTurnRadps) {
    return Validation::refuse(kInvalidMessage, "velocity command out of range");
  }
  return {};
}

Validation validateControl(const transport::CmdControl& cmd, const core::RobotConfig& robot) {
  if (!std::isfinite(cmd.stamp_s)) {
    return Validation::refuse(kInvalidMessage, "control stamp is not finite");
  }
  using C = transport::CmdControl::Command;
  switch (cmd.command) {
    case C::stop:
    case C::cancel:
    case C::resume:
    case C::take_control:
    case C::release_control:
      return {};
    case C::set_mode:
      if (cmd.mode == "click" || cmd.mode == "joystick") {
        return {};
      }
      return Validation::refuse(kInvalidMessage, "unknown mode '" + cmd.mode + "'");
    case C::set_joints:
      if (cmd.joints_deg.empty()) {
        return Validation::refuse(kInvalidMessage, "set_joints without joints");
      }
      for (const auto& [name, value] : cmd.joints_deg) {
        if (robot.joints_deg.count(name) == 0) {
          return Validation::refuse(kInvalidMessage, "unknown joint '" + name + "'");
        }
        if (!std::isfinite(value)) {
          return Validation::refuse(kInvalidMessage, "joint '" + name + "' is not finite");
        }
      }
      return {};
  }
  return Validation::refuse(kInvalidMessage, "unknown control command");
}

}  // namespace clickgo::service
