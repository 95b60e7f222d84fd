#include "clickgo/safety/supervisor.hpp"

#include <cmath>
#include <utility>

namespace clickgo::safety {

Supervisor::Supervisor(const agent::Clock& clock, core::Polygon2D footprint_m, SafetyConfig config,
                       const agent::Clock* sensor_clock)
    : clock_(clock),
      sensor_(sensor_clock != nullptr ? *sensor_clock : clock),
      config_(config),
      governor_(std::move(footprint_m), config.governor),
      watchdog_(config.command_timeout_s),
      lidar_(config.lidar_stale_s),
      odometry_(config.odometry_stale_s) {}

void Supervisor::onCommandDeadlineMissed() {
  if (joystick_) {
    watchdog_.clear();
  }
}

void Supervisor::onScan(const agent::LidarScan& scan) {
  lidar_.onSample(sensor_.now_s());
  governor_.setScan(scan);
}

void Supervisor::onJoystick(const JoystickInput& cmd) {
  if (link_ != LinkState::up) {
    return;
  }
  JoystickInput c = cmd;
  if (!std::isfinite(c.v_mps) || !std::isfinite(c.w_radps)) {
    c.v_mps = 0.0;
    c.w_radps = 0.0;
  }
  const bool moving = c.deadman && (std::abs(c.v_mps) > config_.joystick_epsilon ||
                                    std::abs(c.w_radps) > config_.joystick_epsilon);
  if (!c.deadman) {
    c.v_mps = 0.0;
    c.w_radps = 0.0;
  }
  joystick_ = c;
  joystick_moving_ = moving;
  watchdog_.feed(clock_.now_s());
  if (moving) {
    takeover_pending_ = true;
    mode_ = ControlMode::joystick;
  }
}

void Supervisor::dropJoystick() {
  joystick_.reset();
  joystick_moving_ = false;
  watchdog_.clear();
}

void Supervisor::operatorStop() {
  joystick_.reset();
  joystick_moving_ = false;
  watchdog_.clear();
  setCause("operator");
}

void Supervisor::setCause(const std::string& cause) {
  if (cause == cause_) {
    return;
  }
  const double now = clock_.now_s();
  if (cause_ == "obstacle") {
    obstacle_cleared_s_ = now;
  }
  const bool flicker =
      cause == "obstacle" && obstacle_cleared_s_ && now - *obstacle_cleared_s_ < kStopEventRearm_s;
  if (!cause.empty() && !flicker) {
    events_.push_back({SafetyEvent::Kind::stop, cause});
  }
  cause_ = cause;
}

void Supervisor::updateLink(SafetyOutput& out) {
  if (link_ != last_link_) {
    if (link_ != LinkState::up) {
      out.suspend_goal = link_ == LinkState::lost;
      joystick_.reset();
      joystick_moving_ = false;
      watchdog_.clear();
    }
    last_link_ = link_;
  }
}

SafetyOutput Supervisor::update(double nav_v_mps, double nav_w_radps, bool goal_active) {
  SafetyOutput out;
  const double now = clock_.now_s();
  updateLink(out);
  out.suspend_goal = out.suspend_goal && goal_active;

  std::string cause;
  double v = 0.0;
  double w = 0.0;
  const bool joystick_live = joystick_ && !watchdog_.expired(now);
  if (joystick_ && !joystick_live) {
    if (joystick_moving_) {
      cause = "watchdog";  // the stream stopped while it asked for motion
    }
    joystick_.reset();
    joystick_moving_ = false;
  }
  if (link_ != LinkState::up) {
    cause = link_ == LinkState::lost ? "link_lost" : "";
  } else if (joystick_live && joystick_moving_) {
    if (takeover_pending_ && goal_active) {
      out.cancel_goal = true;
    }
    v = joystick_->v_mps;
    w = joystick_->w_radps;
    out.from_joystick = true;
  } else if (goal_active && !joystick_live) {
    v = nav_v_mps;
    w = nav_w_radps;
  }
  takeover_pending_ = false;
  const double sensor_now = sensor_.now_s();
  if (lidar_.stale(sensor_now) && (v != 0.0 || w != 0.0 || goal_active)) {
    cause = "lidar_stale";
    v = 0.0;
    w = 0.0;
  }
  if (odometry_.stale(sensor_now) && (v != 0.0 || w != 0.0 || goal_active)) {
    cause = "odometry_stale";  // no idea where the robot is: stand still
    v = 0.0;
    w = 0.0;
  }
  const GovernedCommand g = governor_.govern(v, w, sensor_now);
  out.v_mps = g.v_mps;
  out.w_radps = g.w_radps;
  out.limit = g.limit;
  if (cause.empty() && g.limit == Limit::obstacle && g.v_mps == 0.0 && g.w_radps == 0.0) {
    cause = "obstacle";
  }
  if (cause.empty() && (cause_ == "operator" || cause_ == "watchdog") && !joystick_moving_ &&
      !goal_active) {
    cause = cause_;  // held until new input, so the operator sees why the robot stopped
  }
  setCause(cause);
  out.stop_cause = cause_;
  return out;
}

std::vector<SafetyEvent> Supervisor::takeEvents() {
  std::vector<SafetyEvent> e;
  e.swap(events_);
  return e;
}

}  // namespace clickgo::safety
