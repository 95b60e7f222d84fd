/// @file control_cycle.cpp
/// @brief ControlCycle (see control_cycle.hpp).

#include "clickgo/cycle/control_cycle.hpp"

#include <cmath>

namespace clickgo::cycle {

namespace {
/// A tick is due this close before its time: the sensor clock advances by sums of floating
/// point steps, and a tick due at exactly the next step must not slip by a whole step.
constexpr double kTickSlack_s = 1e-6;
}  // namespace

safety::SafetyConfig safetyConfigFor(const core::RobotConfig& robot) {
  safety::SafetyConfig c;
  c.governor = safety::governorConfigFor(robot);
  return c;
}

ControlCycle::ControlCycle(agent::RobotDriver& driver, const core::RobotConfig& robot,
                           const agent::Clock& steady, const agent::Clock& sensor_clock,
                           const CycleConfig& config)
    : driver_(driver),
      steady_(steady),
      sensor_(sensor_clock),
      config_(config),
      controller_(sensor_clock, robot, config.controller),
      supervisor_(steady, robot.footprint_m, config.safety, &sensor_clock) {}

template <typename T>
void ControlCycle::keep(std::vector<T>& v, T value) {
  if (v.size() >= CycleTimings::kMaxKept) {
    v.erase(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2));
  }
  v.push_back(value);
}

const Sensed& ControlCycle::sense() {
  const double start_s = steady_.now_s();
  double hook_s = 0.0;
  sensed_ = Sensed{};
  if (auto odom = driver_.latestOdometry()) {
    controller_.onOdometry(*odom);
    if (!last_odom_stamp_s_ || odom->stamp_s != *last_odom_stamp_s_) {
      sensed_.new_odometry = true;
      supervisor_.onOdometry();  // a new sample (a driver gives the latest again)
      keep(timings_.odometry_age_s, sensor_.now_s() - odom->stamp_s);
      last_odom_stamp_s_ = odom->stamp_s;
    }
    sensed_.odometry = std::move(odom);
  }
  if (auto scan = driver_.takeScan()) {
    controller_.onScan(*scan);
    supervisor_.onScan(*scan);
    sensed_.scan = std::move(scan);
  }
  if (auto frame = driver_.takeFrame()) {
    if (frame_hook_) {
      const double hook_start_s = steady_.now_s();
      frame_hook_(*frame);
      hook_s = steady_.now_s() - hook_start_s;
    }
    controller_.onFrame(*frame);
    sensed_.frame = std::move(frame);
  }
  sense_compute_s_ = steady_.now_s() - start_s - hook_s;
  return sensed_;
}

const CycleOutput& ControlCycle::act(bool tick_now) {
  const double start_s = steady_.now_s();
  const double t_s = sensor_.now_s();
  output_.ticked = false;
  output_.goal_changed = false;
  if (tick_now || t_s + kTickSlack_s >= next_nav_tick_s_) {
    output_.nav = controller_.tick();
    output_.ticked = true;
    next_nav_tick_s_ = t_s + config_.nav_period_s;
  }
  const bool goal_driving = core::isGoalDriving(controller_.status().state);
  {
    std::vector<safety::MovingDisc> people;
    for (const auto& p : controller_.people())
      people.push_back({p.position_m, p.velocity_mps, p.radius_m});
    supervisor_.setPeople(std::move(people));
  }
  output_.safety = supervisor_.update(output_.nav.v_mps, output_.nav.w_radps, goal_driving);
  if (output_.safety.cancel_goal) {
    controller_.cancel();  // the operator's joystick took over
    output_.nav = {};
    output_.goal_changed = true;
  }
  if (output_.safety.suspend_goal) {
    controller_.suspend("link lost");
    output_.nav = {};
    output_.goal_changed = true;
  }
  const double command_s = steady_.now_s();
  driver_.commandVelocity(output_.safety.v_mps, output_.safety.w_radps);
  commanded_v_mps_ = output_.safety.v_mps;
  commanded_w_radps_ = output_.safety.w_radps;
  keep(timings_.command_steady_s, command_s);
  keep(timings_.compute_s, sense_compute_s_ + (command_s - start_s));
  sense_compute_s_ = 0.0;
  return output_;
}

const CycleOutput& ControlCycle::run(bool tick_now) {
  sense();
  return act(tick_now);
}

void ControlCycle::halt() {
  output_.nav = {};
  driver_.commandVelocity(0.0, 0.0);
  commanded_v_mps_ = commanded_w_radps_ = 0.0;
}

CycleTimings ControlCycle::takeTimings() {
  CycleTimings out;
  std::swap(out, timings_);
  return out;
}

}  // namespace clickgo::cycle
