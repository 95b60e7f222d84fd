#include "clickgo/nav/controller.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <deque>
#include <exception>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "clickgo/core/resources.hpp"
#include "clickgo/nav/final_approach.hpp"
#include "clickgo/nav/goal_pipeline.hpp"
#include "clickgo/nav/goal_refiner.hpp"
#include "clickgo/nav/localizer.hpp"
#include "clickgo/nav/passage_guide.hpp"
#include "clickgo/nav/person_yield.hpp"
#include "reactive_navigator.hpp"

namespace clickgo::nav {

namespace {

enum class Phase { reactive, approach };

ApproachLimits limitsFor(const core::RobotConfig& r, const ControllerConfig& c) {
  ApproachLimits l;
  l.max_speed_mps = r.max_speed_mps;
  l.max_turn_rate_radps = core::degToRad(r.max_turn_rate_dps);
  l.max_accel_mps2 = r.max_accel_mps2;
  l.position_tolerance_m = std::min(0.004, c.goal_tolerance_m * 0.5);
  l.heading_tolerance_rad = std::min(0.006, c.heading_tolerance_rad * 0.3);
  return l;
}

YieldLimits yieldLimitsFor(const core::RobotConfig& r) {
  YieldLimits l;
  l.max_speed_mps = r.max_speed_mps;
  l.max_turn_rate_radps = core::degToRad(r.max_turn_rate_dps);
  l.max_accel_mps2 = r.max_accel_mps2;
  l.max_turn_accel_radps2 = 2.0 * l.max_turn_rate_radps;  // as the safety governor assumes
  return l;
}

}  // namespace

struct Controller::Impl {
  const agent::Clock& clock;
  core::RobotConfig robot;
  ControllerConfig config;
  core::CameraRig rig;
  Localizer localizer;
  std::unique_ptr<ReactiveNavigator> navigator;
  FinalApproach approach;
  FrameStore frames;
  std::optional<agent::LidarScan> scan;
  tracking::PeopleTracker tracker;
  PassageGuide guide;
  PersonYield yielder;
  bool yielding = false;                  // out of a walking person's way (person_yield.hpp)
  std::optional<core::Pose2D> guide_via;  // the via point the navigator was sent to
  std::function<void(const NavStatusInfo&)> callback;
  GoalRefiner refiner;
  struct GreyFrame {
    std::uint64_t frame_id = 0;
    double stamp_s = 0.0;
    core::JointValues joints_deg;
    cv::Mat grey;
  };
  std::deque<GreyFrame> grey_frames;  // the last few frames with images, for clicks
  static constexpr std::size_t kGreyFrames = 8;

  NavStatusInfo status;
  Phase phase = Phase::reactive;
  bool has_goal = false;
  double last_tick_s = -1.0;
  double best_distance_m = 0.0;
  double best_distance_time_s = 0.0;
  double goal_start_s = 0.0;
  double stale_since_s = -1.0;
  double collision_since_s = -1.0;
  double backoff_until_s = -1e9;
  bool detour_active = false;
  int detours = 0;  // since the last progress
  double travelled_m = 0.0;
  double start_distance_m = 0.0;
  core::Pose2D last_pose;
  core::Pose2D detour_from;
  double detour_start_s = 0.0;
  double detour_end_s = -1e9;

  /// Free length along a direction (base frame) in a corridor as wide as the robot.
  double freeLength(double dir_rad, const std::vector<Eigen::Vector2d>& obstacles) const {
    double half_width = 0.0;
    for (const auto& v : robot.footprint_m)
      half_width = std::max(half_width, std::abs(v.y()));
    half_width += 0.05;
    double free_m = 3.0;
    const double c = std::cos(dir_rad), sn = std::sin(dir_rad);
    for (const auto& p : obstacles) {
      const double along = c * p.x() + sn * p.y();
      const double across = -sn * p.x() + c * p.y();
      if (along > 0.0 && std::abs(across) < half_width)
        free_m = std::min(free_m, along);
    }
    return free_m;
  }

  void startDetour(double now, const core::Pose2D& pose,
                   const std::vector<Eigen::Vector2d>& obstacles) {
    const core::Pose2D rel = core::compose(core::inverse(pose), status.goal_odom);
    const double bearing = std::atan2(rel.y_m, rel.x_m);
    double footprint_radius = 0.0;
    for (const auto& v : robot.footprint_m)
      footprint_radius = std::max(footprint_radius, v.norm());
    // The freer side (judged square to the goal), then the smallest turn away from the goal
    // direction that leaves at least half a metre of free way.
    const double side =
        freeLength(bearing + 1.57, obstacles) >= freeLength(bearing - 1.57, obstacles) ? 1.0 : -1.0;
    double best_dir = bearing + side * 1.57, len = 0.0;
    for (const double off : {0.8, 1.0, 1.2, 1.4, 1.57, 1.8, 2.1}) {
      const double dir = bearing + side * off;
      len = std::min(1.0, freeLength(dir, obstacles) - footprint_radius - 0.05);
      best_dir = dir;
      if (len >= 0.5)
        break;
    }
    detour_end_s = now;  // do not retry at once even when no detour is possible
    if (len < 0.3)
      return;
    const core::Pose2D via =
        core::compose(pose, core::Pose2D{len * std::cos(best_dir), len * std::sin(best_dir), 0.0});
    detour_active = true;
    detour_from = pose;
    detour_start_s = now;
    navigator->navigateTo(via);
  }

  /// True when the footprint moved 0.15 m backwards touches no obstacle point.
  bool rearIsClear(const std::vector<Eigen::Vector2d>& obstacles) const {
    const core::Pose2D back{-0.15, 0.0, 0.0};
    for (const auto& p : obstacles) {
      const Eigen::Vector2d local = core::transformPoint(core::inverse(back), p);
      if (local.x() < 0.0 && pointInInflatedPolygon(robot.footprint_m, local, 0.03))
        return false;
    }
    return true;
  }

  /// Passages (passage_guide.hpp): the guide's verdict for this cycle. A command when the
  /// guide drives itself or gave up, else the navigator is aimed at its via point or the goal.
  std::optional<VelocityCommand> followGuide(double now, const core::Pose2D& pose, double v,
                                             double dt,
                                             const std::vector<Eigen::Vector2d>& obstacles) {
    const GuideCommand g = guide.update(now, pose, v, dt, obstacles);
    if (g.progress)
      best_distance_time_s = now;
    switch (g.kind) {
      case GuideCommand::Kind::failed:
        finish(NavState::failed, g.reason);
        return VelocityCommand{};
      case GuideCommand::Kind::drive:
        if (navigator->active())
          navigator->cancel();
        guide_via.reset();
        detour_active = false;
        return VelocityCommand{g.v_mps, g.w_radps};
      case GuideCommand::Kind::via:
        if (!guide_via || !navigator->active() ||
            std::hypot(guide_via->x_m - g.via.x_m, guide_via->y_m - g.via.y_m) > 0.03) {
          detour_active = false;
          navigator->navigateTo(g.via);
          guide_via = g.via;
        }
        return std::nullopt;
      case GuideCommand::Kind::none:
        if (guide_via) {
          guide_via.reset();
          navigator->navigateTo(status.goal_odom);
        }
        return std::nullopt;
    }
    return std::nullopt;
  }

  void endDetour(double now) {
    detour_active = false;
    detour_end_s = now;
    navigator->navigateTo(status.goal_odom);
  }

  Impl(const agent::Clock& c, core::RobotConfig r, ControllerConfig cfg)
      : clock(c),
        robot(std::move(r)),
        config(std::move(cfg)),
        rig(robot.rig()),
        localizer([&] {
          LocalizerConfig lc;
          lc.use_scan_matching = config.use_scan_matching;
          return lc;
        }()),
        approach(limitsFor(robot, config)),
        tracker(config.tracking),
        guide(robot),
        yielder(robot.footprint_m, yieldLimitsFor(robot)),
        refiner(rig) {
    if (config.navigator_ini.empty())
      config.navigator_ini = core::resourcePath("nav/reactive.ini");
    navigator =
        std::make_unique<ReactiveNavigator>(robot, config.navigator_ini, config.ptg_cache_dir);
  }

  ClickContext context() const {
    ClickContext ctx;
    ctx.robot = &robot;
    ctx.rig = &rig;
    ctx.frames = &frames;
    ctx.localizer = &localizer;
    ctx.scan = scan ? &*scan : nullptr;
    ctx.now_s = clock.now_s();
    ctx.stale_frame_s = config.stale_frame_s;
    ctx.clearance_margin_m = navigator->tuning().clearance_margin_m;
    return ctx;
  }

  void setState(NavState s, std::string reason) {
    const bool changed = s != status.state || reason != status.reason;
    status.state = s;
    status.reason = std::move(reason);
    if (changed && callback) {
      try {
        callback(status);
      } catch (const std::exception& e) {
        spdlog::warn("nav state callback threw: {}", e.what());
      }
    }
  }

  double distanceToGoal() const {
    const core::Pose2D p = localizer.pose();
    return std::hypot(status.goal_odom.x_m - p.x_m, status.goal_odom.y_m - p.y_m);
  }

  GoalResult start(std::uint64_t goal_id, const GoalResult& r) {
    if (!r.accepted)
      return r;
    navigator->cancel();
    refiner.stop();
    status.goal_id = goal_id;
    status.goal_odom = r.goal_odom;
    status.goal_refinements = 0;
    has_goal = true;
    phase = Phase::reactive;
    approach.reset();
    goal_start_s = clock.now_s();
    best_distance_m = distanceToGoal();
    best_distance_time_s = goal_start_s;
    detour_active = false;
    detour_end_s = -1e9;
    detours = 0;
    collision_since_s = -1.0;
    backoff_until_s = -1e9;
    travelled_m = 0.0;
    start_distance_m = best_distance_m;
    last_pose = localizer.pose();
    status.distance_left_m = best_distance_m;
    stale_since_s = -1.0;
    guide.start(last_pose, status.goal_odom);
    guide_via.reset();
    yielder.reset();
    yielding = false;
    if (scan)
      guide.onScan(*scan, localizer.poseAt(scan->stamp_s).value_or(last_pose));
    setState(NavState::navigating, "");
    return r;
  }

  void finish(NavState s, const std::string& reason) {
    navigator->cancel();
    refiner.stop();
    guide.stop();
    has_goal = false;
    setState(s, reason);
  }

  /// Obstacles from the latest scan, moved into the base frame at `pose_now`.
  std::vector<Eigen::Vector2d> obstaclesNow(const core::Pose2D& pose_now) const {
    std::vector<Eigen::Vector2d> pts;
    if (!scan)
      return pts;
    pts = scanPointsInBase(*scan);
    const auto scan_pose = localizer.poseAt(scan->stamp_s);
    if (scan_pose) {
      const core::Pose2D now_T_scan = core::compose(core::inverse(pose_now), *scan_pose);
      for (auto& p : pts)
        p = core::transformPoint(now_T_scan, p);
    }
    return pts;
  }

  /// Lidar obstacles in the odometry frame (for the refiner's floor masks).
  std::vector<Eigen::Vector2d> obstaclesOdom() const {
    std::vector<Eigen::Vector2d> pts;
    if (!scan)
      return pts;
    pts = scanPointsInBase(*scan);
    const core::Pose2D scan_pose = localizer.poseAt(scan->stamp_s).value_or(localizer.pose());
    for (auto& p : pts)
      p = core::transformPoint(scan_pose, p);
    return pts;
  }

  /// Engages the refiner on an accepted click when the clicked frame's image is kept.
  void startRefiner(std::uint64_t frame_id) {
    if (!config.refine_goal)
      return;
    for (const GreyFrame& f : grey_frames) {
      if (f.frame_id != frame_id)
        continue;
      const auto pose = localizer.poseAt(f.stamp_s);
      if (!pose)
        return;
      RefinerView v{f.grey, *pose, f.joints_deg, obstaclesOdom()};
      if (refiner.start(v, {status.goal_odom.x_m, status.goal_odom.y_m}))
        spdlog::debug("goal refiner engaged for goal {}", status.goal_id);
      return;
    }
  }

  /// A frame with an image while a refinement is due: match and move the goal.
  void refineWith(const agent::CameraFrame& frame, const cv::Mat& grey) {
    if (!has_goal || status.state != NavState::navigating)
      return;
    const double dist = distanceToGoal();
    if (!refiner.due(dist))
      return;
    const auto pose = localizer.poseAt(frame.stamp_s);
    if (!pose)
      return;
    RefinerView v{grey, *pose, frame.joints_deg, obstaclesOdom()};
    const auto r = refiner.refine(v, {status.goal_odom.x_m, status.goal_odom.y_m}, dist);
    if (!r)
      return;
    status.goal_odom.x_m = r->goal_odom.x();
    status.goal_odom.y_m = r->goal_odom.y();
    status.goal_refinements = refiner.refinements();
    best_distance_m = std::min(best_distance_m, distanceToGoal());
    guide.moveGoal(status.goal_odom);
    if (phase == Phase::reactive && !detour_active && !guide_via)
      navigator->navigateTo(status.goal_odom);
  }

  VelocityCommand tick() {
    const double now = clock.now_s();
    const double dt = last_tick_s < 0.0 ? 0.05 : std::clamp(now - last_tick_s, 0.0, 0.5);
    last_tick_s = now;
    frames.prune(now, config.stale_frame_s + 1.0);
    if (!has_goal || status.state == NavState::suspended)
      return {};
    const core::Pose2D pose = localizer.pose();
    const auto odom = localizer.latestOdometry();
    const double v = odom ? odom->v_mps : 0.0;
    const double w = odom ? odom->w_radps : 0.0;
    const double dist = distanceToGoal();
    status.distance_left_m = dist;

    // Sensor health: no fresh scan -> stop (and fail if it lasts).
    const bool scan_fresh = scan && now - scan->stamp_s <= config.lidar_stale_s;
    if (!scan_fresh) {
      if (stale_since_s < 0.0)
        stale_since_s = now;
      if (now - stale_since_s > navigator->tuning().stuck_timeout_s) {
        finish(NavState::failed, "lidar stale: no scan for too long");
        return {};
      }
      status.reason = "lidar stale";
      best_distance_time_s = now;  // no stuck verdict while we hold still on purpose
      return {};
    }
    stale_since_s = -1.0;
    if (status.reason == "lidar stale")
      status.reason.clear();

    // Stuck: no progress for stuck_timeout_s.
    const NavTuning& tune = navigator->tuning();
    if (dist < best_distance_m - tune.stuck_progress_m) {
      best_distance_m = dist;
      best_distance_time_s = now;
      detours = 0;
    }
    std::vector<YieldPerson> people;  // only giving way needs them here
    if (config.track_people && config.give_way) {
      for (const auto& p : tracker.predicted(pose, now))
        people.push_back({p.position_m, p.velocity_mps, p.radius_m});
    }
    const bool people_about = !people.empty();
    // Giving way to people is not circling; with people walking about the way is longer.
    const double step_m = std::hypot(pose.x_m - last_pose.x_m, pose.y_m - last_pose.y_m);
    if (!yielding)
      travelled_m += people_about ? 0.5 * step_m : step_m;
    last_pose = pose;
    // No circling: a way much longer than the straight line means there is none.
    const double budget_m = 2.0 * start_distance_m + 3.0;
    if (travelled_m > budget_m) {
      finish(NavState::failed, "blocked: no way to the goal found within " +
                                   std::to_string(static_cast<int>(budget_m)) + " m of travel");
      return {};
    }
    if (phase == Phase::reactive && now - best_distance_time_s > tune.stuck_timeout_s) {
      finish(NavState::failed, "stuck: no progress toward the goal for " +
                                   std::to_string(static_cast<int>(tune.stuck_timeout_s)) + " s");
      return {};
    }

    const std::vector<Eigen::Vector2d> obstacles = obstaclesNow(pose);
    // People: out of the way of someone whose walk reaches the robot even where it stands.
    const core::Pose2D goal_rel = core::compose(core::inverse(pose), status.goal_odom);
    const YieldCommand y = config.give_way
                               ? yielder.update(pose, people, obstacles, v, w,
                                                Eigen::Vector2d(goal_rel.x_m, goal_rel.y_m))
                               : YieldCommand{};
    if (y.active) {
      if (!yielding) {
        yielding = true;
        navigator->cancel();
        guide_via.reset();
        detour_active = false;
        phase = Phase::reactive;
        approach.reset();
        collision_since_s = -1.0;
        backoff_until_s = -1e9;
      }
      best_distance_time_s = now;  // giving way is not being stuck
      setState(NavState::navigating, "giving way to a person");
      return {y.v_mps, y.w_radps};
    }
    if (yielding) {
      yielding = false;
      best_distance_time_s = now;
      guide.resumeAfterPause();
      setState(NavState::navigating, "");
    }
    return drive(now, dt, pose, v, w, dist, obstacles, people_about);
  }

  /// The navigation proper (no one to give way to): final approach, passage guide, reactive
  /// navigator, detours.
  VelocityCommand drive(double now, double dt, const core::Pose2D& pose, double v, double w,
                        double dist, const std::vector<Eigen::Vector2d>& obstacles,
                        bool people_about) {
    const NavTuning& tune = navigator->tuning();
    if (phase == Phase::reactive && guide.stage() != PassageGuide::Stage::backing) {
      if (dist <= tune.approach_radius_m &&
          approachIsClear(pose, status.goal_odom, robot.footprint_m, obstacles,
                          tune.clearance_margin_m, approach.limits().turn_first_rad)) {
        navigator->cancel();
        phase = Phase::approach;
        approach.reset();
      }
    }
    if (phase == Phase::approach && approach.phase() == ApproachPhase::driving &&
        !approachIsClear(pose, status.goal_odom, robot.footprint_m, obstacles, 0.0,
                         approach.limits().turn_first_rad)) {
      // Something (a person) stepped into the way: back to the reactive navigator, or
      // wait when already next to the goal.
      if (dist > 0.3) {
        phase = Phase::reactive;
      } else {
        best_distance_time_s = std::max(best_distance_time_s, now - 1.0);
        return {};
      }
    }
    if (phase == Phase::approach) {
      const ApproachCommand c = approach.step(pose, v, w, status.goal_odom, dt);
      if (c.phase == ApproachPhase::done) {
        finish(NavState::arrived, "");
        return {};
      }
      setState(c.phase == ApproachPhase::aligning ? NavState::aligning : NavState::navigating,
               status.reason);
      return {c.v_mps, c.w_radps};
    }
    // Reactive navigation. A symmetric dilemma (e.g. a block right ahead) can make the
    // reactive method hesitate between both sides: after a short time without progress,
    // commit to the freer side with a temporary via point (a detour).
    navigator->setState(now, pose, v, w);
    if (const auto c = followGuide(now, pose, v, dt, obstacles))
      return *c;
    if (guide.stage() != PassageGuide::Stage::free) {
      // the guide leads (a via point before a door): no detours of our own
    } else if (detour_active) {
      const double moved = std::hypot(pose.x_m - detour_from.x_m, pose.y_m - detour_from.y_m);
      if (moved > 0.6 || now - detour_start_s > 5.0)
        endDetour(now);
    } else if (now - best_distance_time_s > 2.5 && now - detour_end_s > 2.0 && detours < 3) {
      ++detours;
      startDetour(now, pose, obstacles);
    }
    if (!navigator->active())
      navigator->navigateTo(status.goal_odom);
    navigator->setObstacles(obstacles, robot.lidar.z_m, true);
    const NavStep s = navigator->step();
    if (s.kind == NavStep::Kind::failed && people_about && config.give_way &&
        s.reason.rfind("target blocked", 0) == 0) {
      // Someone walking about stands between the robot and the goal for now: try again
      // (the stuck timer bounds the retries).
      navigator->cancel();
      return {};
    }
    if (s.kind == NavStep::Kind::failed) {
      finish(NavState::failed, s.reason);
      return {};
    }
    // Something (a person) is inside the robot's shape and the navigator freezes: back off
    // slowly when the way behind is clear, so that both can pass.
    collision_since_s =
        s.apparent_collision ? (collision_since_s < 0 ? now : collision_since_s) : -1.0;
    if (collision_since_s >= 0.0 && now - collision_since_s > 1.0 && now > backoff_until_s + 2.0) {
      backoff_until_s = now + 3.5;  // about 0.35 m back
    }
    if (now < backoff_until_s) {
      best_distance_time_s = std::max(best_distance_time_s, now - 6.0);
      return rearIsClear(obstacles) ? VelocityCommand{-0.1, 0.0} : VelocityCommand{};
    }
    if (s.kind == NavStep::Kind::reached && guide_via)
      return {};  // at the point before the door: the guide takes over next cycle
    if (s.kind == NavStep::Kind::reached && detour_active) {
      endDetour(now);
      return {};
    }
    if (s.kind == NavStep::Kind::reached) {
      // MRPT thinks it is there but the straight way is not clear: hand over anyway when
      // the footprint at the goal is free (checked at submit), else fail.
      if (dist <= tune.approach_radius_m) {
        phase = Phase::approach;
        approach.reset();
        return {};
      }
      // Stopped short (e.g. someone stood in the way): try again; the stuck timer and the
      // travel budget bound the retries.
      navigator->navigateTo(status.goal_odom);
      return {};
    }
    return {s.v_mps, s.w_radps};
  }
};

Controller::Controller(const agent::Clock& clock, core::RobotConfig robot, ControllerConfig config)
    : impl_(std::make_unique<Impl>(clock, std::move(robot), std::move(config))) {}

Controller::~Controller() = default;

void Controller::onOdometry(const agent::OdometrySample& odom) {
  impl_->localizer.onOdometry(odom);
}

void Controller::onScan(const agent::LidarScan& scan) {
  if (!std::isfinite(scan.stamp_s) || scan.ranges_m.empty() || !std::isfinite(scan.angle_min_rad) ||
      !std::isfinite(scan.angle_increment_rad)) {
    return;
  }
  try {
    impl_->localizer.onScan(scan);
  } catch (const std::exception& e) {
    spdlog::warn("scan matching failed: {}", e.what());
  }
  if (impl_->config.track_people) {
    const auto at_scan = impl_->localizer.poseAt(scan.stamp_s);
    impl_->tracker.update(scan, at_scan ? *at_scan : impl_->localizer.pose());
  }
  if (impl_->has_goal) {
    const auto at_scan = impl_->localizer.poseAt(scan.stamp_s);
    const std::vector<bool> person_beams =
        impl_->config.track_people ? impl_->tracker.personBeams(scan.stamp_s) : std::vector<bool>{};
    impl_->guide.onScan(scan, at_scan ? *at_scan : impl_->localizer.pose(), person_beams);
  }
  impl_->scan = scan;
}

void Controller::onFrame(const agent::CameraFrame& frame) {
  impl_->frames.add(frame.frame_id, FrameInfo{frame.stamp_s, frame.joints_deg});
  if (!impl_->config.refine_goal || frame.bgr.empty() || frame.bgr.type() != CV_8UC3 ||
      !std::isfinite(frame.stamp_s)) {
    return;
  }
  try {
    Impl::GreyFrame g{frame.frame_id, frame.stamp_s, frame.joints_deg, {}};
    cv::cvtColor(frame.bgr, g.grey, cv::COLOR_BGR2GRAY);
    impl_->refineWith(frame, g.grey);
    impl_->grey_frames.push_back(std::move(g));
    while (impl_->grey_frames.size() > Impl::kGreyFrames)
      impl_->grey_frames.pop_front();
  } catch (const std::exception& e) {
    spdlog::warn("goal refiner failed: {}", e.what());
  }
}

bool Controller::wantsFrameImage() const {
  return impl_->config.refine_goal && impl_->has_goal &&
         impl_->status.state == NavState::navigating && impl_->refiner.due(impl_->distanceToGoal());
}

GoalResult Controller::submitClick(const ClickGoal& goal) {
  const GoalResult r = evaluateClick(goal, impl_->context());
  GoalResult out = impl_->start(goal.goal_id, r);
  if (out.accepted) {
    try {
      impl_->startRefiner(goal.frame_id);
    } catch (const std::exception& e) {
      spdlog::warn("goal refiner failed: {}", e.what());
    }
  }
  return out;
}

GoalResult Controller::submitGoalOdom(std::uint64_t goal_id, const core::Pose2D& goal_odom,
                                      bool keep_heading) {
  core::Pose2D g = goal_odom;
  const core::Pose2D now = impl_->localizer.pose();
  if (keep_heading)
    g.yaw_rad = now.yaw_rad;
  const GoalResult r = evaluateOdomGoal(g, now, impl_->context());
  return impl_->start(goal_id, r);
}

void Controller::cancel() {
  if (impl_->has_goal || impl_->status.state == NavState::suspended) {
    impl_->finish(NavState::cancelled, "cancelled");
  }
}

void Controller::suspend(const std::string& reason) {
  if (!impl_->has_goal)
    return;
  impl_->navigator->cancel();
  impl_->setState(NavState::suspended, reason);
}

void Controller::resume() {
  if (impl_->status.state != NavState::suspended || !impl_->has_goal)
    return;
  impl_->phase = Phase::reactive;
  impl_->approach.reset();
  impl_->best_distance_time_s = impl_->clock.now_s();
  impl_->setState(NavState::navigating, "");
}

VelocityCommand Controller::tick() {
  try {
    VelocityCommand c = impl_->tick();
    if (!std::isfinite(c.v_mps) || !std::isfinite(c.w_radps))
      return {};
    return c;
  } catch (const std::exception& e) {
    spdlog::error("controller tick failed: {}", e.what());
    return {};
  }
}

NavStatusInfo Controller::status() const {
  return impl_->status;
}

std::vector<core::Pose2D> Controller::plannedPath() const {
  std::vector<core::Pose2D> path;
  if (!impl_->has_goal)
    return path;
  if (impl_->phase == Phase::reactive)
    path = impl_->navigator->plannedPath();
  // Final approach segment (or the rest of the way) to the goal.
  if (path.empty())
    path.push_back(impl_->localizer.pose());
  path.push_back(impl_->status.goal_odom);
  return path;
}

core::Pose2D Controller::pose() const {
  return impl_->localizer.pose();
}

std::optional<core::Pose2D> Controller::poseAt(double stamp_s) const {
  return impl_->localizer.poseAt(stamp_s);
}

void Controller::setStateCallback(std::function<void(const NavStatusInfo&)> callback) {
  impl_->callback = std::move(callback);
}

std::vector<tracking::PeopleTracker::Predicted> Controller::people() const {
  if (!impl_->config.track_people)
    return {};
  return impl_->tracker.predicted(impl_->localizer.pose(), impl_->clock.now_s());
}

}  // namespace clickgo::nav
