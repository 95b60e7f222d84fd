#include "clickgo/safety/supervisor.hpp"

#include <cmath>
#include <utility>

namespace clickgo::safety {

const char* controlModeName(ControlMode m) {
  return m == ControlMode::joystick ? "joystick" : "click";
}

Supervisor::Supervisor(const agent::Clock& clock, const agent::Clock& wall,
                       core::Polygon2D footprint_m, SafetyConfig config,
                       const agent::Clock* sensor_clock)
    : clock_(clock),
      wall_(wall),
      sensor_(sensor_clock != nullptr ? *sensor_clock : clock),
      config_(config),
      governor_(std::move(footprint_m), config.governor),
      watchdog_(config.command_timeout_s),
      lidar_(config.lidar_stale_s),
      link_(config.link_timeout_s),
      joystick_guard_(config.max_command_age_s),
      goal_guard_(config.max_command_age_s),
      control_guard_(config.max_command_age_s) {}

void Supervisor::onHeartbeat(double sender_send_stamp_s) {
  if (!std::isfinite(sender_send_stamp_s)) {
    return;
  }
  const LinkState before = link_.state();
  offset_.onOneWay(sender_send_stamp_s, wall_.now_s());
  link_.onHeartbeat(clock_.now_s());
  if (before != LinkState::up) {
    joystick_guard_.onReconnect(sender_send_stamp_s);
    goal_guard_.onReconnect(sender_send_stamp_s);
    control_guard_.onReconnect(sender_send_stamp_s);
  }
}

void Supervisor::onHeartbeatEcho(double t1, double t2, double t3, double t4) {
  offset_.onEcho(t1, t2, t3, t4);
}

void Supervisor::onLiveliness(bool alive) {
  link_.onLiveliness(alive, clock_.now_s());
}

void Supervisor::onHeartbeatMatched(int matched_writers) {
  link_.onMatched(matched_writers, clock_.now_s());
}

void Supervisor::onCommandDeadlineMissed() {
  if (joystick_) {
    watchdog_.clear();
  }
}

void Supervisor::onScan(const agent::LidarScan& scan) {
  lidar_.onSample(sensor_.now_s());
  governor_.setScan(scan);
}

Admission Supervisor::onJoystick(const JoystickInput& cmd) {
  if (link_.update(clock_.now_s()) != LinkState::up) {
    return Admission::no_link;
  }
  const Admission a = joystick_guard_.admit(cmd.stamp_s, cmd.seq, wall_.now_s(), offset_.offset());
  if (a != Admission::accepted) {
    return a;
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
  return a;
}

Admission Supervisor::admitGoal(double sender_stamp_s) {
  if (link_.update(clock_.now_s()) != LinkState::up) {
    return Admission::no_link;
  }
  // Goal ids are not sequence numbers: only the stamps are checked.
  return goal_guard_.admit(sender_stamp_s, ++goal_seq_, wall_.now_s(), offset_.offset());
}

Admission Supervisor::admitControl(double sender_stamp_s, std::uint64_t seq) {
  if (link_.update(clock_.now_s()) != LinkState::up) {
    return Admission::no_link;
  }
  return control_guard_.admit(sender_stamp_s, seq, wall_.now_s(), offset_.offset());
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

void Supervisor::updateLink(double now_s, SafetyOutput& out) {
  const LinkState s = link_.update(now_s);
  if (s != last_link_) {
    if (s == LinkState::up) {
      events_.push_back({SafetyEvent::Kind::link, "up"});
    } else if (s == LinkState::lost) {
      events_.push_back({SafetyEvent::Kind::link, "lost"});
      out.suspend_goal = true;
      joystick_.reset();
      joystick_moving_ = false;
      watchdog_.clear();
      offset_.reset();
    }
    last_link_ = s;
  }
}

SafetyOutput Supervisor::update(double nav_v_mps, double nav_w_radps, bool goal_active) {
  SafetyOutput out;
  const double now = clock_.now_s();
  updateLink(now, out);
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
  if (link_.state() != LinkState::up) {
    cause = link_.state() == LinkState::lost ? "link_lost" : "";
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
  const GovernedCommand g = governor_.govern(v, w, sensor_now);
  out.v_mps = g.v_mps;
  out.w_radps = g.w_radps;
  out.limit = g.limit;
  if (cause.empty() && g.limit == Limit::obstacle && g.v_mps == 0.0 && g.w_radps == 0.0) {
    cause = "obstacle";
  }
  if (cause.empty() && cause_ == "operator" && !joystick_moving_ && !goal_active) {
    cause = "operator";  // held until new input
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
