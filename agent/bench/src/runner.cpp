/// @file runner.cpp
/// @brief One trial: simulator + Controller, a simulated operator's click, ground truth.

#include "clickgo/bench/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iomanip>
#include <random>
#include <sstream>

#include "clickgo/cycle/control_cycle.hpp"
#include "clickgo/nav/controller.hpp"
#include "clickgo/nav/goal_refiner.hpp"

namespace clickgo::bench {

namespace {

using WallClock = std::chrono::steady_clock;

double seconds(WallClock::duration d) {
  return std::chrono::duration<double>(d).count();
}

/// CPU time of the calling thread (excludes time other processes hold the cores).
double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// True when the world point lies on the floor mark (a rectangle).
bool onMark(const sim::FloorMark& m, const Eigen::Vector2d& point_m) {
  const core::Pose2D mp{m.center_m.x(), m.center_m.y(), core::degToRad(m.yaw_deg)};
  const Eigen::Vector2d local = core::transformPoint(core::inverse(mp), point_m);
  return std::abs(local.x()) <= m.size_m.x() / 2 && std::abs(local.y()) <= m.size_m.y() / 2;
}

/// The floor mark containing the goal, if any (the paper's target area).
const sim::FloorMark* goalMark(const sim::World& world) {
  for (const auto& m : world.floor_marks) {
    if (onMark(m, {world.goal.x_m, world.goal.y_m})) {
      return &m;
    }
  }
  return nullptr;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * (v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

/// The simulator is the driver; nothing between them.
class DirectRig final : public TrialRig {
 public:
  DirectRig(const sim::World& world, const core::RobotConfig& robot, const sim::SimOptions& o)
      : sim_(world, robot, o) {}
  sim::Simulator& simulator() override { return sim_; }
  agent::RobotDriver& driver() override { return sim_; }
  const agent::Clock& sensorClock() override { return sim_.clock(); }
  void step(double dt_s) override { sim_.step(dt_s); }
  bool framesCarryImages() const override { return false; }

 private:
  sim::Simulator sim_;
};

}  // namespace

std::unique_ptr<TrialRig> directRig(const sim::World& world, const core::RobotConfig& robot,
                                    const sim::SimOptions& options) {
  return std::make_unique<DirectRig>(world, robot, options);
}

double TrialResult::posError() const {
  return std::hypot(dx_m, dy_m);
}

double minTime(double distance_m, double max_speed_mps, double max_accel_mps2) {
  if (!(distance_m > 0.0) || !(max_speed_mps > 0.0) || !(max_accel_mps2 > 0.0))
    return 0.0;
  const double ramp_m = max_speed_mps * max_speed_mps / max_accel_mps2;  // accel + decel
  if (distance_m >= ramp_m)
    return distance_m / max_speed_mps + max_speed_mps / max_accel_mps2;
  return 2.0 * std::sqrt(distance_m / max_accel_mps2);
}

TrialResult runTrial(const sim::World& world, const core::RobotConfig& robot,
                     const RunOptions& options, int trial_index, const RigFactory& make_rig) {
  TrialResult r;
  sim::SimOptions so;
  so.noise = options.noise;
  so.seed = options.seed * 1000003ULL + static_cast<std::uint64_t>(trial_index);
  so.render_camera = false;  // the operator clicks through truePixelOf
  const std::unique_ptr<TrialRig> rig =
      make_rig ? make_rig(world, robot, so) : directRig(world, robot, so);
  sim::Simulator& simulator = rig->simulator();

  // The robot's own control cycle, safety included; no console: the link is up, the bench
  // is the operator.
  cycle::CycleConfig cc;
  cc.controller.navigator_ini = options.navigator_ini;
  cc.controller.ptg_cache_dir = options.ptg_cache_dir;
  cc.controller.use_scan_matching = options.use_scan_matching;
  cc.safety = cycle::safetyConfigFor(robot);
  if (options.give_way) {
    cc.controller.give_way = true;
    cc.safety.governor.escape_people = true;
    cc.safety.governor.people_slow_zone_m = 0.5;
  }
  cc.nav_period_s = options.control_period_s;
  const auto t_init = WallClock::now();
  cycle::ControlCycle loop(rig->driver(), robot, rig->sensorClock(), rig->sensorClock(), cc);
  nav::Controller& controller = loop.controller();
  loop.supervisor().setLink(safety::LinkState::up);
  r.init_time_s = seconds(WallClock::now() - t_init);

  std::mt19937_64 click_rng(so.seed ^ 0x9e3779b97f4a7c15ULL);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double dt = options.control_period_s;
  std::optional<std::uint64_t> latest_frame;

  const auto t_run = WallClock::now();
  const double cpu_run = threadCpuSeconds();
  // A frame with its image rendered now (stamp, joints and view of this instant), for the
  // clicked frame and the goal refiner's moments; rendering is not counted in the cycle.
  auto renderedNow = [&](std::uint64_t frame_id) {
    agent::CameraFrame f;
    f.frame_id = frame_id;
    f.stamp_s = simulator.time_s();
    f.joints_deg = simulator.joints();
    f.bgr = simulator.renderNow();
    return f;
  };
  // Rendering (the simulator's, not the robot's work) is done in the frame hook and not
  // counted in the cycle's time.
  double render_wall_s = 0.0, render_cpu_s = 0.0;
  loop.setFrameHook([&](agent::CameraFrame& f) {
    if (!rig->framesCarryImages() && f.bgr.empty() && controller.wantsFrameImage()) {
      const auto w0 = WallClock::now();
      const double cpu0 = threadCpuSeconds();
      f = renderedNow(f.frame_id);
      render_wall_s += seconds(WallClock::now() - w0);
      render_cpu_s += threadCpuSeconds() - cpu0;
    }
  });
  std::uint64_t commands_sent = 0;
  auto cycle = [&]() {
    rig->step(dt);
    render_wall_s = render_cpu_s = 0.0;
    const auto c0 = WallClock::now();
    const double cpu0 = threadCpuSeconds();
    const cycle::Sensed& in = loop.sense();
    if (in.frame)
      latest_frame = in.frame->frame_id;
    loop.act();
    r.cycle_cpu_times_s.push_back(threadCpuSeconds() - cpu0 - render_cpu_s);
    r.cycle_times_s.push_back(seconds(WallClock::now() - c0) - render_wall_s);
    rig->commandsSent(++commands_sent);
  };
  const int settle_steps = static_cast<int>(std::ceil(options.settle_s / dt));
  for (int i = 0; i < settle_steps; ++i)
    cycle();

  // The simulated operator clicks where the true goal appears in the true camera.
  const Eigen::Vector2d goal_xy{world.goal.x_m, world.goal.y_m};
  const auto pixel = simulator.truePixelOf(goal_xy);
  const double click_time = simulator.time_s();
  bool accepted = false;
  if (!options.operator_click) {
    const nav::GoalResult g =
        controller.submitGoalOdom(static_cast<std::uint64_t>(trial_index) + 1,
                                  core::compose(core::inverse(world.start), world.goal), false);
    accepted = g.accepted;
    if (!accepted)
      r.reason = "refused: " + std::string(core::refusalCode(g.refusal));
  } else if (!pixel) {
    r.reason = "the goal is not visible in the camera";
  } else if (!latest_frame) {
    r.reason = "no camera frame";
  } else {
    // The operator clicks on the latest frame, seen now (the robot is at rest); its image is
    // rendered only when the goal refiner can use it (far clicks: rendering is slow).
    const core::Pose2D at = simulator.truePose();
    if (!rig->framesCarryImages() && std::hypot(goal_xy.x() - at.x_m, goal_xy.y() - at.y_m) >=
                                         nav::RefinerConfig{}.min_click_distance_m - 0.3) {
      controller.onFrame(renderedNow(*latest_frame));
    }
    nav::ClickGoal click;
    click.goal_id = static_cast<std::uint64_t>(trial_index) + 1;
    click.frame_id = *latest_frame;
    const double sigma = simulator.noise().click_sigma_px;
    click.pixel = {pixel->u + sigma * n01(click_rng), pixel->v + sigma * n01(click_rng)};
    const core::Pose2D truth = simulator.truePose();
    const double dyaw_goal = core::wrapAngle(world.goal.yaw_rad - truth.yaw_rad);
    if (std::abs(dyaw_goal) > 1e-6)
      click.heading_rad = dyaw_goal;
    const nav::GoalResult g = controller.submitClick(click);
    accepted = g.accepted;
    if (!accepted)
      r.reason = "refused: " + std::string(core::refusalCode(g.refusal));
  }
  double end_time = click_time;
  if (accepted) {
    const double timeout = world.timeout_s;
    while (simulator.time_s() - click_time < timeout) {
      cycle();
      const nav::NavState st = controller.status().state;
      if (st == nav::NavState::arrived || st == nav::NavState::failed ||
          st == nav::NavState::cancelled) {
        break;
      }
    }
    end_time = simulator.time_s();
    const nav::NavStatusInfo st = controller.status();
    r.final_state = nav::navStateName(st.state);
    r.goal_refinements = st.goal_refinements;
    if (st.state == nav::NavState::failed) {
      r.reason = "failed: " + st.reason;
    } else if (st.state != nav::NavState::arrived) {
      r.reason = "timeout";
    }
    // Let the robot come to rest (zero command) before measuring.
    rig->driver().commandVelocity(0.0, 0.0);
    rig->commandsSent(++commands_sent);
    for (int i = 0; i < 6; ++i)
      rig->step(dt);
  } else {
    r.final_state = "refused";
  }
  r.wall_time_s = seconds(WallClock::now() - t_run);
  r.cpu_time_s = threadCpuSeconds() - cpu_run;
  r.sim_time_s = simulator.time_s();
  r.time_s = end_time - click_time;
  const core::Pose2D truth = simulator.truePose();
  const core::Pose2D err = core::compose(core::inverse(world.goal), truth);
  r.dx_m = err.x_m;
  r.dy_m = err.y_m;
  r.dyaw_rad = core::wrapAngle(truth.yaw_rad - world.goal.yaw_rad);
  r.path_m = simulator.pathLength_m();
  r.collided = simulator.collided();
  for (const sim::ContactKind kind :
       {sim::ContactKind::robot_moving, sim::ContactKind::robot_still}) {
    if (const auto c = simulator.firstContact(kind))
      r.contacts.push_back(*c);
  }
  std::sort(
      r.contacts.begin(), r.contacts.end(),
      [](const sim::CollisionEvent& a, const sim::CollisionEvent& b) { return a.t_s < b.t_s; });
  for (const auto& c : r.contacts) {
    (c.kind == sim::ContactKind::robot_moving ? r.contact_robot_moving : r.contact_robot_still) =
        true;
  }
  r.t_min_s =
      minTime(std::hypot(world.goal.x_m - world.start.x_m, world.goal.y_m - world.start.y_m),
              robot.max_speed_mps, robot.max_accel_mps2);
  r.samples_lost = rig->samplesLost();
  bool inside = r.posError() <= 0.10;
  if (const sim::FloorMark* m = goalMark(world)) {
    inside = onMark(*m, {truth.x_m, truth.y_m});
  }
  r.success = r.final_state == "arrived" && !r.collided && inside;
  if (r.success) {
    r.reason.clear();
  } else if (!r.contacts.empty()) {
    // A contact fails the trial whatever the navigator said; say which kind, then the rest.
    std::string why;
    for (const auto& c : r.contacts)
      why += (why.empty() ? "" : "; ") + contactReason(c);
    r.reason = r.reason.empty() ? why : why + "; " + r.reason;
  } else if (r.reason.empty()) {
    r.reason = r.collided ? "collision" : "stopped outside the target area";
  }
  return r;
}

std::string contactReason(const sim::CollisionEvent& c) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(2);
  if (c.kind == sim::ContactKind::robot_moving) {
    os << "contact: the robot moved into " << c.what << " at " << std::abs(c.v_mps) << " m/s";
  } else {
    os << "contact: " << c.what << " walked into the robot at rest";
  }
  os << " (t " << c.t_s << " s)";
  return os.str();
}

nlohmann::json trialJson(const TrialResult& t) {
  nlohmann::json contacts = nlohmann::json::array();
  for (const auto& c : t.contacts) {
    contacts.push_back({{"kind", sim::contactKindName(c.kind)},
                        {"what", c.what},
                        {"t_s", c.t_s},
                        {"v_mps", c.v_mps},
                        {"w_radps", c.w_radps},
                        {"approach_mps", c.approach_mps},
                        {"x_m", c.pose.x_m},
                        {"y_m", c.pose.y_m}});
  }
  return {{"dx_m", t.dx_m},
          {"dy_m", t.dy_m},
          {"dyaw_rad", t.dyaw_rad},
          {"time_s", t.time_s},
          {"t_min_s", t.t_min_s},
          {"path_m", t.path_m},
          {"collided", t.collided},
          {"contact_robot_moving", t.contact_robot_moving},
          {"contact_robot_still", t.contact_robot_still},
          {"contacts", contacts},
          {"success", t.success},
          {"reason", t.reason},
          {"goal_refinements", t.goal_refinements},
          {"final_state", t.final_state},
          {"samples_lost", t.samples_lost}};
}

Summary summarize(const sim::World& world, const core::RobotConfig& robot,
                  const std::vector<TrialResult>& trials) {
  Summary s;
  s.trials = static_cast<int>(trials.size());
  s.t_min_s =
      minTime(std::hypot(world.goal.x_m - world.start.x_m, world.goal.y_m - world.start.y_m),
              robot.max_speed_mps, robot.max_accel_mps2);
  if (trials.empty())
    return s;
  std::vector<double> cycles, cpu_cycles;
  double sim_t = 0.0, wall_t = 0.0, cpu_t = 0.0;
  int successes = 0;
  for (const auto& t : trials) {
    s.mean_pos_err_m += t.posError();
    s.max_pos_err_m = std::max(s.max_pos_err_m, t.posError());
    s.mean_abs_dyaw_rad += std::abs(t.dyaw_rad);
    s.mean_time_s += t.time_s;
    s.collisions += t.collided ? 1 : 0;
    s.contacts_robot_moving += t.contact_robot_moving ? 1 : 0;
    s.contacts_robot_still += t.contact_robot_still ? 1 : 0;
    successes += t.success ? 1 : 0;
    cycles.insert(cycles.end(), t.cycle_times_s.begin(), t.cycle_times_s.end());
    cpu_cycles.insert(cpu_cycles.end(), t.cycle_cpu_times_s.begin(), t.cycle_cpu_times_s.end());
    cpu_t += t.cpu_time_s;
    sim_t += t.sim_time_s;
    wall_t += t.wall_time_s;
    s.mean_init_s += t.init_time_s;
  }
  const double n = static_cast<double>(trials.size());
  s.mean_pos_err_m /= n;
  s.mean_abs_dyaw_rad /= n;
  s.mean_time_s /= n;
  s.mean_init_s /= n;
  s.success_rate = successes / n;
  s.cycle_median_ms = 1e3 * percentile(cycles, 0.5);
  s.cycle_p99_ms = 1e3 * percentile(cycles, 0.99);
  s.cycle_max_ms = 1e3 * percentile(cycles, 1.0);
  s.cycle_cpu_median_ms = 1e3 * percentile(cpu_cycles, 0.5);
  s.cycle_cpu_p99_ms = 1e3 * percentile(cpu_cycles, 0.99);
  s.speed_x_realtime = wall_t > 0.0 ? sim_t / wall_t : 0.0;
  s.cpu_speed_x_realtime = cpu_t > 0.0 ? sim_t / cpu_t : 0.0;
  return s;
}

nlohmann::json toJson(const sim::World& world, const std::string& robot_file,
                      const RunOptions& options, const std::vector<TrialResult>& trials,
                      const Summary& s) {
  nlohmann::json j;
  j["world"] = world.name;
  j["world_file"] = world.file;
  j["robot_file"] = robot_file;
  j["noise"] = options.noise == sim::NoiseKind::ideal ? "ideal" : "realistic";
  j["seed"] = options.seed;
  j["control_period_s"] = options.control_period_s;
  j["via"] = options.via;
  nlohmann::json arr = nlohmann::json::array();
  for (const auto& t : trials)
    arr.push_back(trialJson(t));
  j["trials"] = arr;
  j["summary"] = {{"mean_pos_err_m", s.mean_pos_err_m},
                  {"max_pos_err_m", s.max_pos_err_m},
                  {"mean_abs_dyaw_rad", s.mean_abs_dyaw_rad},
                  {"mean_time_s", s.mean_time_s},
                  {"t_min_s", s.t_min_s},
                  {"success_rate", s.success_rate},
                  {"collisions", s.collisions},
                  {"contacts_robot_moving", s.contacts_robot_moving},
                  {"contacts_robot_still", s.contacts_robot_still}};
  j["timing"] = {{"control_cycle_median_ms", s.cycle_median_ms},
                 {"control_cycle_p99_ms", s.cycle_p99_ms},
                 {"control_cycle_max_ms", s.cycle_max_ms},
                 {"control_cycle_cpu_median_ms", s.cycle_cpu_median_ms},
                 {"control_cycle_cpu_p99_ms", s.cycle_cpu_p99_ms},
                 {"bench_speed_x_realtime", s.speed_x_realtime},
                 {"bench_cpu_speed_x_realtime", s.cpu_speed_x_realtime},
                 {"navigator_init_mean_s", s.mean_init_s}};
  if (const auto p = paperFigures(world.name)) {
    j["paper"] = {{"table", p->table},
                  {"mean_pos_err_m", p->mean_pos_err_m},
                  {"max_pos_err_m", p->max_pos_err_m},
                  {"mean_time_s", p->mean_time_s}};
    if (p->mean_abs_f_rad)
      j["paper"]["mean_abs_dyaw_rad"] = *p->mean_abs_f_rad;
  }
  return j;
}

std::string humanTable(const sim::World& world, const Summary& s) {
  std::ostringstream os;
  os << std::fixed;
  os << "world " << world.name << ": " << s.trials << " trials, t_min " << std::setprecision(2)
     << s.t_min_s << " s\n";
  os << "                      mean err   max err   mean |dyaw|   mean time   success   "
        "collisions   moved into   walked into\n";
  os << "  ClickGo             " << std::setw(6) << std::setprecision(1) << s.mean_pos_err_m * 100
     << " cm  " << std::setw(5) << s.max_pos_err_m * 100 << " cm  " << std::setw(7)
     << std::setprecision(3) << s.mean_abs_dyaw_rad << " rad  " << std::setw(7)
     << std::setprecision(2) << s.mean_time_s << " s  " << std::setw(6) << std::setprecision(0)
     << s.success_rate * 100 << " %  " << std::setw(10) << s.collisions << "   " << std::setw(10)
     << s.contacts_robot_moving << "   " << std::setw(11) << s.contacts_robot_still << "\n";
  if (const auto p = paperFigures(world.name)) {
    os << "  paper (" << p->table << ")    " << std::setw(6) << std::setprecision(1)
       << p->mean_pos_err_m * 100 << " cm  " << std::setw(5) << p->max_pos_err_m * 100 << " cm  ";
    if (p->mean_abs_f_rad) {
      os << std::setw(7) << std::setprecision(3) << *p->mean_abs_f_rad << " rad  ";
    } else {
      os << "      n/a      ";
    }
    os << std::setw(7) << std::setprecision(2) << p->mean_time_s << " s\n";
  } else {
    os << "  paper               (no experiment for this world)\n";
  }
  os << std::setprecision(2) << "  time / t_min "
     << (s.t_min_s > 0 ? s.mean_time_s / s.t_min_s : 0.0) << "   control cycle median "
     << std::setprecision(3) << s.cycle_median_ms << " ms, p99 " << s.cycle_p99_ms << " ms, max "
     << s.cycle_max_ms << " ms (wall); CPU median " << s.cycle_cpu_median_ms << " ms, p99 "
     << s.cycle_cpu_p99_ms << " ms\n  bench speed " << std::setprecision(1) << s.speed_x_realtime
     << "x real time (wall), " << s.cpu_speed_x_realtime << "x (CPU time) (navigator init "
     << std::setprecision(2) << s.mean_init_s << " s per trial, not counted)\n";
  return os.str();
}

}  // namespace clickgo::bench
