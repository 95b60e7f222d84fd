#include "clickgo/service/agent_service.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <set>
#include <thread>
#include <variant>

#include "clickgo/agent/clock.hpp"
#include "clickgo/cycle/control_cycle.hpp"
#include "clickgo/hardware/hardware_driver.hpp"
#include "clickgo/nav/controller.hpp"
#include "clickgo/safety/supervisor.hpp"
#include "clickgo/service/control_arbiter.hpp"
#include "clickgo/service/validation.hpp"
#include "clickgo/sim/simulator.hpp"
#include "clickgo/transport/node.hpp"
#include "inbox.hpp"
#include "json_log.hpp"
#include "refusal_log.hpp"
#include "setup.hpp"
#include "telemetry.hpp"
#include "video_encoder.hpp"

namespace clickgo::service {
namespace {

/// Local wall clock: system seconds (wire stamps).
class SystemClock final : public agent::Clock {
 public:
  double now_s() const override { return transport::wireNow_s(); }
};

constexpr double kControlPeriodS = 0.01;   // wall time between control iterations
constexpr double kOdomPeriodS = 0.05;      // odometry publication (sim time)
constexpr double kStatusPeriodS = 0.5;     // nav_status at least at 2 Hz (wall)
constexpr double kRefusalStatusS = 0.05;   // a refusal's status at most at 20 Hz (wall)
constexpr double kPathPeriodS = 1.0;       // path at least at 1 Hz (wall)
constexpr double kHeartbeatPeriodS = 0.1;  // 10 Hz (wall)
constexpr double kTruthPeriodS = 1.0;      // sim_truth (sim time)
constexpr double kMaxStepS = 0.05;         // a stalled loop never jumps further (wall)

using detail::Inbound;

}  // namespace

struct AgentService::Impl {
  Impl(const AgentOptions& o, std::ostream& out, hardware::HardwareParts parts)
      : options(o),
        log(out, o.log_json),
        robot(core::loadRobotConfig(o.robot_file)),
        driver_owner(parts.base ? detail::makeHardware(std::move(parts), wall)
                                : detail::makeSimulator(o, robot)),
        driver(*driver_owner),
        sim(dynamic_cast<agent::SimulationControl*>(driver_owner.get())),
        hw(dynamic_cast<hardware::HardwareDriver*>(driver_owner.get())),
        sensor_clock(sim != nullptr ? sim->clock() : static_cast<const agent::Clock&>(wall)),
        start_wall_s(wall.now_s()),
        cycle(driver, robot, steady, sensor_clock, detail::cycleConfig(o, robot)),
        controller(cycle.controller()),
        supervisor(cycle.supervisor()),
        robot_id(o.robot_id.empty() ? robot.name : o.robot_id),
        arbiter(steady, wall, robot_id),
        node(detail::nodeOptions(o, robot_id)) {
    controller.setStateCallback([this](const nav::NavStatusInfo& s) { onNavState(s); });
    createEndpoints();
  }

  ~Impl() {
    stop();
    // The readers go first: their Fast DDS callbacks post into the inbox, which is declared
    // after them and so would be destroyed before them.
    goal_r.reset();
    control_r.reset();
    velocity_r.reset();
    heartbeat_r.reset();
    link_report_r.reset();
  }

  /// Seconds for the log: simulated time, or seconds since the start on a real robot.
  double logTime() const { return sim != nullptr ? sim->time_s() : wall.now_s() - start_wall_s; }

  // ----- setup -----
  void createEndpoints() {
    self = node.participantId();
    robots_w = node.createWriter<transport::RobotAnnouncement>();
    video_w = node.createWriter<transport::VideoFrame>();
    detail::VideoStreamSettings vs;
    vs.encoding = options.video_encoding;
    vs.jpeg_quality = options.jpeg_quality;
    vs.bitrate_kbps = options.video_kbps;
    video = std::make_unique<detail::VideoEncoder>(*video_w, vs, steady);
    description_w = node.createWriter<transport::RobotDescription>();
    odometry_w = node.createWriter<transport::Odometry>();
    scan_w = node.createWriter<transport::Scan>();
    status_w = node.createWriter<transport::NavStatus>();
    path_w = node.createWriter<transport::Path>();
    heartbeat_w = node.createWriter<transport::Heartbeat>();

    auto callbacks = [this](auto type_tag) {
      using M = decltype(type_tag);
      return detail::inboxCallbacks<M>(inbox, self, steady, wall);
    };
    goal_r = node.createReader<transport::CmdGoal>(callbacks(transport::CmdGoal{}));
    control_r = node.createReader<transport::CmdControl>(callbacks(transport::CmdControl{}));
    auto vel_cb = callbacks(transport::CmdVelocity{});
    vel_cb.on_deadline_missed = [this] {
      inbox.post(detail::DeadlineMissed{}, transport::Sender{}, steady.now_s(), wall.now_s());
    };
    velocity_r = node.createReader<transport::CmdVelocity>(vel_cb);
    heartbeat_r = node.createReader<transport::Heartbeat>(callbacks(transport::Heartbeat{}));
    link_report_r = node.createReader<transport::LinkReport>(callbacks(transport::LinkReport{}));

    checkNoOtherAgent();
    transport::RobotDescription d;
    d.robot_id = robot_id;
    d.robot = robot;
    d.robot.calibration_file.clear();
    description_w->write(d);
    transport::RobotAnnouncement a;
    a.robot_id = robot_id;
    a.name = robot.name;
    a.model = robot.name;
    a.capabilities = {"click_goal", "joystick", "sim"};
    if (!robot.joints_deg.empty()) {
      a.capabilities.push_back("pan_tilt");
    }
    robots_w->write(a);
  }

  /// One agent per robot id: throws DuplicateRobotError when another participant already
  /// announces this robot id (checked before this agent announces itself).
  void checkNoOtherAgent() {
    if (const auto other = findOtherAnnouncer(node, robot_id, options.duplicate_check_s)) {
      const std::string who = other->subject.empty() ? other->participant : other->subject;
      throw DuplicateRobotError("another agent already announces robot id '" + robot_id +
                                "' on domain " + std::to_string(options.domain_id) +
                                " (participant " + who + "); give this one another --robot-id");
    }
  }

  // ----- threads -----
  void start() {
    if (running.exchange(true)) {
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex);
      const nav::NavStatusInfo st = controller.status();
      log.write(logTime(), "nav_state",
                {{"state", nav::navStateName(st.state)}, {"reason", st.reason}, {"goal_id", 0}});
    }
    control_thread = std::thread([this] { controlLoop(); });
    video->start();
  }

  void stop() {
    if (!running.exchange(false)) {
      return;
    }
    inbox.notify();

    if (control_thread.joinable()) {
      control_thread.join();
    }
    video->stop();
    std::lock_guard<std::mutex> lock(mutex);
    cycle.halt();
    log.write(logTime(), "stop", {{"cause", "shutdown"}});
    logTruth();
  }

  void controlLoop() {
    double last = steady.now_s();
    double next_wake = last;
    while (running.load()) {
      const double now = steady.now_s();
      if (now < next_wake) {
        // Woken early by a goal or a control command: act on it at once, but run a control
        // cycle early only when it changed something (a stop, an accepted goal...): refused
        // input, however much of it, costs no extra cycle.
        std::lock_guard<std::mutex> lock(mutex);
        act_now = drainInbox() || act_now;
        if (!act_now) {
          inbox.wait(next_wake - steady.now_s(), [this] { return !running.load(); });
          continue;
        }
      }
      const double dt_sim = std::min(now - last, kMaxStepS) * options.realtime_factor;
      last = now;
      {
        std::lock_guard<std::mutex> lock(mutex);
        act_now = false;
        if (last_iteration_s > 0.0 && control_periods.size() < kMaxPeriodsKept) {
          control_periods.push_back(now - last_iteration_s);
        }
        last_iteration_s = now;
        try {
          iterate(dt_sim);
        } catch (const std::exception& e) {
          // Nothing may end this thread (std::terminate): hold the robot still and go on.
          spdlog::error("control iteration failed: {}", e.what());
          cycle.halt();
        }
      }
      if (now >= next_wake) {
        next_wake += kControlPeriodS;
      }
      if (next_wake < steady.now_s()) {
        next_wake = steady.now_s();  // fell behind: do not try to catch up
      }
      inbox.wait(next_wake - steady.now_s(), [this] { return !running.load(); });
    }
  }

  /// One control iteration; `mutex` held.
  void iterate(double dt_sim) {
    // A goal that arrived is acted on in this very iteration: an immediate tick.
    bool tick_now = drainInbox();
    if (dt_sim > 0.0) {
      if (sim != nullptr) {
        sim->step(dt_sim);
      }
    }
    const double t = sensor_clock.now_s();
    publishSensed(cycle.sense(), t);
    // Rendering a frame takes a few milliseconds: take what arrived meanwhile too.
    tick_now = drainInbox() || tick_now;
    updateControl();
    applySafety(cycle.act(tick_now));
    publishPeriodic(t);
  }

  bool drainInbox() {
    detail::Inbox::Batch batch = inbox.take();
    for (const auto& o : batch.overflow) {
      const bool limited = std::string_view(o.code) == "rate_limited";
      refuseCommand(o.topic, o.code,
                    limited ? "more commands than the agent takes"
                            : "this console is not in control of the robot",
                    o.from, 0, o.count);
    }
    if (batch.dropped_other > 0) {
      refuseCommand("clickgo/*", core::CommandRefusal::rate_limited,
                    "input from too many consoles at once", transport::Sender{}, 0,
                    batch.dropped_other);
    }
    bool goal = false;
    for (const auto& in : batch.items) {
      std::visit(
          [&](const auto& m) {
            using T = std::decay_t<decltype(m)>;
            if constexpr (std::is_same_v<T, transport::CmdGoal>) {
              goal = handleGoal(m, in) || goal;
            } else if constexpr (std::is_same_v<T, transport::CmdControl>) {
              handleControl(m, in);
            } else if constexpr (std::is_same_v<T, transport::CmdVelocity>) {
              handleVelocity(m, in);
            } else if constexpr (std::is_same_v<T, transport::Heartbeat>) {
              arbiter.onHeartbeat(in.from, m);
            } else if constexpr (std::is_same_v<T, transport::LinkReport>) {
              video->onLinkReport(in.from.participant, m);
            } else if constexpr (std::is_same_v<T, detail::WriterGone>) {
              arbiter.onWriterGone(in.from);
            } else if constexpr (std::is_same_v<T, detail::DeadlineMissed>) {
              supervisor.onCommandDeadlineMissed();
            } else {
              refuseCommand(m.topic, core::CommandRefusal::invalid_message, m.why, in.from, 0);
            }
          },
          in.message);
    }
    return goal;
  }

  /// Every refused command: the JSON event (goal_refused too for goals), the code in the
  /// next nav_status. `count` > 1 reports that many refusals of one kind at once.
  void refuseCommand(const char* topic, const std::string& code, const std::string& reason,
                     const transport::Sender& from, std::uint64_t goal_id,
                     std::uint64_t count = 1) {
    refusals.refuse(logTime(), steady.now_s(), {topic, code, reason, arbiter.nameOf(from), count},
                    from.participant, goal_id);
  }
  void refuseCommand(const char* topic, core::CommandRefusal code, const std::string& reason,
                     const transport::Sender& from, std::uint64_t goal_id,
                     std::uint64_t count = 1) {
    refuseCommand(topic, core::commandRefusalCode(code), reason, from, goal_id, count);
  }

  bool handleGoal(const transport::CmdGoal& g, const Inbound& in) {
    const char* topic = "clickgo/cmd_goal";
    const Validation v = validateGoal(g);
    if (!v.ok) {
      refuseCommand(topic, v.code, v.reason, in.from, g.goal_id);
      return false;
    }
    if (const auto r = arbiter.admit(in.from, CommandStream::goal, g.stamp_s, 0)) {
      refuseCommand(topic, *r, refusalWords(*r), in.from, g.goal_id);
      return false;
    }
    if (last_camera_stale) {
      refuseCommand(topic, "stale_frame", "no picture from the camera for a second", in.from,
                    g.goal_id);
      return false;
    }
    if (!goal_ids.insert(g.goal_id)) {
      refuseCommand(topic, core::CommandRefusal::duplicate, "goal id already used", in.from,
                    g.goal_id);
      return false;
    }
    nav::ClickGoal click;
    click.goal_id = g.goal_id;
    click.frame_id = g.frame_id;
    click.pixel = {g.u_px, g.v_px};
    if (g.has_heading) {
      click.heading_rad = g.heading_rad;
    }
    const nav::GoalResult r = controller.submitClick(click);
    if (!r.accepted) {
      refuseCommand(topic, std::string(core::refusalCode(r.refusal)), r.message, in.from,
                    g.goal_id);
      return false;
    }
    supervisor.setMode(safety::ControlMode::click);
    last_goal_received_s = in.received_steady_s;
    first_motion_after_goal_s = 0.0;
    waiting_first_motion = true;
    status_dirty = true;
    return true;
  }

  void applyStop() {
    last_stop_applied_s = steady.now_s();
    act_now = true;
    supervisor.operatorStop();
    if (core::isGoalPending(controller.status().state)) {
      controller.cancel();
    }
    status_dirty = true;
  }

  void handleControl(const transport::CmdControl& c, const Inbound& in) {
    using C = transport::CmdControl::Command;
    const char* topic = "clickgo/cmd_control";
    if (c.command == C::stop) {
      applyStop();  // from anyone, at once: no check may delay a stop
      return;
    }
    const Validation v = validateControl(c, robot);
    if (!v.ok) {
      refuseCommand(topic, v.code, v.reason, in.from, 0);
      return;
    }
    std::optional<core::CommandRefusal> r;
    if (c.command == C::take_control || c.command == C::release_control) {
      r = c.command == C::take_control ? arbiter.takeControl(in.from)
                                       : arbiter.releaseControl(in.from);
      inbox.setController(arbiter.controllerParticipant());  // before its next command
    } else {
      r = arbiter.admit(in.from, CommandStream::control, c.stamp_s, c.seq);
    }
    if (r) {
      std::string words = refusalWords(*r);
      if (*r == core::CommandRefusal::in_control_elsewhere) {
        words = arbiter.controllerName() + " is in control of the robot";
      }
      refuseCommand(topic, *r, words, in.from, 0);
      return;
    }
    switch (c.command) {
      case C::stop:
      case C::take_control:
      case C::release_control:
        break;  // done above; the control change is picked up by applySafety
      case C::cancel:
        controller.cancel();
        break;
      case C::resume:
        if (controller.status().state == nav::NavState::suspended) {
          controller.resume();
          supervisor.setMode(safety::ControlMode::click);
        }
        break;
      case C::set_mode:
        supervisor.setMode(core::parseControlMode(c.mode).value_or(core::ControlMode::click));
        break;
      case C::set_joints:
        driver.commandJoints(robot.clampJoints(c.joints_deg));
        break;
    }
    status_dirty = true;
    act_now = true;
  }

  void handleVelocity(const transport::CmdVelocity& c, const Inbound& in) {
    const char* topic = "clickgo/cmd_velocity";
    const bool release = !c.deadman || (c.v_mps == 0.0 && c.w_radps == 0.0);
    if (release && arbiter.inControl(in.from)) {
      // A deadman release or a zero stick of the controller is never refused.
      supervisor.onJoystick({c.stamp_s, c.seq, 0.0, 0.0, false});
      return;
    }
    const Validation v = validateVelocity(c);
    if (!v.ok) {
      refuseCommand(topic, v.code, v.reason, in.from, 0);
      return;
    }
    if (const auto r = arbiter.admit(in.from, CommandStream::velocity, c.stamp_s, c.seq)) {
      refuseCommand(topic, *r, refusalWords(*r), in.from, 0);
      return;
    }
    const auto mode_before = supervisor.mode();
    supervisor.onJoystick({c.stamp_s, c.seq, c.v_mps, c.w_radps, c.deadman});
    if (supervisor.mode() != mode_before) {
      status_dirty = true;
    }
  }

  /// Driver stamp -> wall stamp (wire): simulated time is mapped; a real robot's stamps are
  /// system-clock seconds already.
  double wallStamp(double stamp_s) const {
    if (sim == nullptr) {
      return stamp_s;
    }
    return wall.now_s() - (sim->time_s() - stamp_s) / options.realtime_factor;
  }

  /// What the cycle read from the driver, on the wire.
  void publishSensed(const cycle::Sensed& in, double t) {
    if (const auto& odom = in.odometry) {
      // At kOdomPeriodS, and at once when the base starts or stops moving: the operator
      // sees the robot react without the period's sampling delay.
      const bool moving = std::abs(odom->v_mps) > 1e-3 || std::abs(odom->w_radps) > 1e-3;
      if (t >= next_odom_s || moving != odom_moving) {
        next_odom_s = t + kOdomPeriodS;
        odom_moving = moving;
        transport::Odometry o;
        o.stamp_s = wallStamp(odom->stamp_s);
        o.pose = controller.pose();
        o.v_mps = odom->v_mps;
        o.w_radps = odom->w_radps;
        odometry_w->write(o);
      }
    }
    if (const auto& scan = in.scan) {
      scan_w->write(
          detail::scanMessage(*scan, wallStamp(scan->stamp_s),
                              controller.poseAt(scan->stamp_s).value_or(controller.pose())));
    }
    if (const auto& frame = in.frame) {
      video->submit(
          detail::frameMessage(*frame, wallStamp(frame->stamp_s),
                               controller.poseAt(frame->stamp_s).value_or(controller.pose())),
          frame->bgr);
    }
    const bool camera_stale = hw != nullptr && hw->cameraStale();
    if (camera_stale != last_camera_stale) {  // clicks are refused stale_frame meanwhile
      log.write(logTime(), camera_stale ? "camera_stale" : "camera_back", {});
      last_camera_stale = camera_stale;
    }
  }

  /// Who is in control and the controller's link, before safety decides.
  void updateControl() {
    supervisor.setLink(arbiter.update());
    const std::string holder = arbiter.controllerParticipant();
    if (holder != last_holder) {
      inbox.setController(holder);
      supervisor.dropJoystick();  // the previous controller's stick drives no more
      if (holder.empty() && core::isGoalDriving(controller.status().state)) {
        controller.suspend("control released");
      }
      log.write(logTime(), "control",
                {{"controller", arbiter.controllerName()}, {"participant", holder}});
      last_holder = holder;
      status_dirty = true;
    }
    for (const auto& e : arbiter.takeEvents()) {
      log.write(logTime(), "link",
                {{"state", core::linkStateName(e.state)}, {"console", e.console}});
      status_dirty = true;
    }
  }

  /// What safety decided in this cycle: status and logs.
  void applySafety(const cycle::CycleOutput& cycle_out) {
    const safety::SafetyOutput& out = cycle_out.safety;
    if (cycle_out.goal_changed) {
      status_dirty = true;
    }
    if (out.stop_cause != stop_cause) {
      status_dirty = true;  // "stopped: CAUSE" reaches the console at once, logged or not
    }
    stop_cause = out.stop_cause;
    if (waiting_first_motion && (std::abs(out.v_mps) > 1e-6 || std::abs(out.w_radps) > 1e-6)) {
      first_motion_after_goal_s = steady.now_s();
      waiting_first_motion = false;
    }
    for (const auto& e : supervisor.takeEvents()) {
      log.write(logTime(), "stop", {{"cause", e.value}});
      status_dirty = true;
    }
  }

  void onNavState(const nav::NavStatusInfo& s) {
    log.write(
        logTime(), "nav_state",
        {{"state", nav::navStateName(s.state)}, {"reason", s.reason}, {"goal_id", s.goal_id}});
    logTruth();
    status_dirty = true;
  }

  void logTruth() {
    if (sim == nullptr) {
      return;  // ground truth exists only in simulation
    }
    const core::Pose2D p = sim->truePose();
    log.write(logTime(), "sim_truth", {{"x", p.x_m}, {"y", p.y_m}, {"yaw", p.yaw_rad}});
  }

  void publishPeriodic(double t) {
    const double now_wall = steady.now_s();
    const nav::NavStatusInfo st = controller.status();
    const core::ControlMode mode = supervisor.mode();
    if (st.state != last_status.state || st.goal_id != last_status.goal_id ||
        st.reason != last_status.reason || mode != last_mode) {
      status_dirty = true;
    }
    // A refusal is reported in the next status, at most every kRefusalStatusS (a flood of
    // refusals must not turn into a flood of statuses).
    const auto& refused = refusals.pending();
    const bool refusal_due = !refused.code.empty() && now_wall >= next_refusal_status_s;
    if (status_dirty || refusal_due || now_wall >= next_status_s) {
      next_refusal_status_s = now_wall + kRefusalStatusS;
      transport::NavStatus s;
      s.stamp_s = wall.now_s();
      s.goal_id = st.goal_id;
      s.state = st.state;
      s.reason = st.reason;
      if (!refused.code.empty()) {
        s.refusal = refused.code;
        s.reason = refused.reason;
        s.refused_participant = refused.participant;
      } else if (!stop_cause.empty() && s.reason.empty()) {
        s.reason = "stopped: " + stop_cause;
      }
      s.goal = st.goal_odom;
      s.distance_left_m = st.distance_left_m;
      s.mode = mode;
      s.controller_id = arbiter.controllerName();
      s.controller_participant = arbiter.controllerParticipant();
      status_w->write(s);
      refusals.clearPending();
      status_dirty = false;
      last_status = st;
      last_mode = mode;
      next_status_s = now_wall + kStatusPeriodS;
    }
    auto path = controller.plannedPath();
    const bool changed =
        path.size() != last_path_size || (!path.empty() && (path.back().x_m != last_path_end.x_m ||
                                                            path.back().y_m != last_path_end.y_m));
    if (changed || now_wall >= next_path_s) {
      transport::Path p;
      p.stamp_s = wall.now_s();
      p.goal_id = st.goal_id;
      p.poses = std::move(path);
      last_path_size = p.poses.size();
      if (!p.poses.empty()) {
        last_path_end = p.poses.back();
      }
      path_w->write(p);
      next_path_s = now_wall + kPathPeriodS;
    }
    if (now_wall >= next_heartbeat_s) {
      for (const auto& h : arbiter.heartbeats()) {
        heartbeat_w->write(h);  // one per console, each echoing that console's last one
      }
      next_heartbeat_s = now_wall + kHeartbeatPeriodS;
    }
    refusals.flush(logTime(), steady.now_s());  // what the once-a-second rule held back
    if (t >= next_truth_s) {
      logTruth();
      next_truth_s = t + kTruthPeriodS;
    }
  }

  AgentSnapshot snapshot() {
    std::lock_guard<std::mutex> lock(mutex);
    AgentSnapshot s;
    s.sim_time_s = logTime();
    s.true_pose = sim != nullptr ? sim->truePose() : controller.pose();
    s.commanded_v_mps = cycle.commandedV_mps();
    s.commanded_w_radps = cycle.commandedW_radps();
    s.true_v_mps = cycle.sensed().odometry ? cycle.sensed().odometry->v_mps : 0.0;
    const auto st = controller.status();
    s.nav_state = nav::navStateName(st.state);
    s.goal_id = st.goal_id;
    s.link = core::linkStateName(supervisor.link());
    s.controller_id = arbiter.controllerName();
    s.consoles = arbiter.consoles();
    s.commands_refused = refusals.commands();
    s.last_stop_applied_s = last_stop_applied_s;
    s.stop_cause = stop_cause;
    s.mode = safety::controlModeName(supervisor.mode());
    s.frames_published = video->framesPublished();
    s.jpeg_bytes_total = video->bytesPublished();
    s.goals_refused = refusals.goals();
    s.last_refusal = refusals.last();
    s.collided = sim != nullptr && sim->collided();
    s.last_goal_received_s = last_goal_received_s;
    s.first_motion_after_goal_s = first_motion_after_goal_s;
    return s;
  }

  // ----- members (construction order matters) -----
  AgentOptions options;
  detail::EventLog log;
  agent::SteadyClock steady;
  SystemClock wall;
  core::RobotConfig robot;
  std::unique_ptr<agent::RobotDriver> driver_owner;
  agent::RobotDriver& driver;
  agent::SimulationControl* sim;     ///< the simulator, or nullptr on a real robot
  hardware::HardwareDriver* hw;      ///< the real robot's streams, or nullptr in simulation
  const agent::Clock& sensor_clock;  ///< the driver's stamps: simulated or system time
  double start_wall_s;
  cycle::ControlCycle cycle;
  nav::Controller& controller;     ///< cycle's
  safety::Supervisor& supervisor;  ///< cycle's
  std::string robot_id;
  ControlArbiter arbiter;
  transport::Node node;
  std::string self;  ///< our participant id
  std::unique_ptr<transport::Writer<transport::RobotAnnouncement>> robots_w;
  std::unique_ptr<transport::Writer<transport::VideoFrame>> video_w;
  std::unique_ptr<transport::Writer<transport::RobotDescription>> description_w;
  std::unique_ptr<transport::Writer<transport::Odometry>> odometry_w;
  bool odom_moving = false;  ///< in the last odometry published
  std::unique_ptr<transport::Writer<transport::Scan>> scan_w;
  std::unique_ptr<transport::Writer<transport::NavStatus>> status_w;
  std::unique_ptr<transport::Writer<transport::Path>> path_w;
  std::unique_ptr<transport::Writer<transport::Heartbeat>> heartbeat_w;
  std::unique_ptr<transport::Reader<transport::CmdGoal>> goal_r;
  std::unique_ptr<transport::Reader<transport::CmdControl>> control_r;
  std::unique_ptr<transport::Reader<transport::CmdVelocity>> velocity_r;
  std::unique_ptr<transport::Reader<transport::Heartbeat>> heartbeat_r;
  std::unique_ptr<transport::Reader<transport::LinkReport>> link_report_r;

  std::mutex mutex;  ///< simulator, controller, supervisor and the state below
  detail::Inbox inbox;

  std::atomic<bool> running{false};
  std::thread control_thread;
  std::unique_ptr<detail::VideoEncoder> video;

  bool last_camera_stale = false;
  std::string stop_cause;
  double next_odom_s = 0.0, next_truth_s = 0.0;
  double next_status_s = 0.0, next_path_s = 0.0, next_heartbeat_s = 0.0;
  bool status_dirty = true;
  nav::NavStatusInfo last_status;
  core::ControlMode last_mode = core::ControlMode::click;
  std::string last_holder;  ///< participant in control at the last cycle
  std::size_t last_path_size = 0;
  core::Pose2D last_path_end;
  detail::Refusals refusals{log};
  static constexpr std::size_t kMaxPeriodsKept = 200000;
  std::vector<double> control_periods;  ///< steady seconds between control iterations
  double last_iteration_s = 0.0, last_stop_applied_s = 0.0;
  bool act_now = false;  ///< input changed something: run a control cycle now
  double next_refusal_status_s = 0.0;
  detail::RecentIds goal_ids;

  double last_goal_received_s = 0.0, first_motion_after_goal_s = 0.0;
  bool waiting_first_motion = false;
};

AgentService::AgentService(const AgentOptions& options, std::ostream& log)
    : impl_(std::make_unique<Impl>(options, log, hardware::HardwareParts{})) {}

AgentService::AgentService(const AgentOptions& options, std::ostream& log,
                           hardware::HardwareParts parts)
    : impl_(std::make_unique<Impl>(options, log, std::move(parts))) {
  if (!impl_->hw) {
    throw std::invalid_argument("AgentService: hardware parts without a base");
  }
}

AgentService::~AgentService() = default;

void AgentService::start() {
  impl_->start();
}
void AgentService::stop() {
  impl_->stop();
}
AgentSnapshot AgentService::snapshot() const {
  return impl_->snapshot();
}
hardware::StreamReport AgentService::waitForHardware(double timeout_s) {
  if (impl_->hw == nullptr) {
    hardware::StreamReport r;
    r.ok = true;
    return r;
  }
  const double end = impl_->steady.now_s() + timeout_s;
  hardware::StreamReport r = impl_->hw->report();
  while (!r.ok && impl_->steady.now_s() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    r = impl_->hw->report();
  }
  if (r.ok) {
    impl_->log.write(impl_->logTime(), "hardware_ready",
                     {{"odom_hz", r.odom_hz},
                      {"scan_hz", r.scan_hz},
                      {"camera_fps", r.camera_fps},
                      {"camera_size", {r.camera_width_px, r.camera_height_px}}});
  }
  return r;
}

std::vector<double> AgentService::takeControlPeriods() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  std::vector<double> out;
  out.swap(impl_->control_periods);
  return out;
}
cycle::CycleTimings AgentService::takeCycleTimings() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->cycle.takeTimings();
}
const std::string& AgentService::robotId() const {
  return impl_->robot_id;
}

bool AgentService::truePixelOf(const Eigen::Vector2d& world_point_m, core::Pixel* pixel) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  if (impl_->sim == nullptr) {
    return false;
  }
  const auto p = impl_->sim->truePixelOf(world_point_m);
  if (p && pixel != nullptr) {
    *pixel = *p;
  }
  return p.has_value();
}

}  // namespace clickgo::service
