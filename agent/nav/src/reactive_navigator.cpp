#include "reactive_navigator.hpp"

#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/core/Clock.h>
#include <mrpt/kinematics/CVehicleVelCmd_DiffDriven.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/nav/reactive/CLogFileRecord.h>
#include <mrpt/nav/reactive/CReactiveNavigationSystem.h>
#include <mrpt/nav/reactive/CRobot2NavInterface.h>
#include <mrpt/poses/CPose2D.h>
#include <spdlog/spdlog.h>
#include <stdlib.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <sstream>

#include "clickgo/core/config_file.hpp"
#include "clickgo/core/user_cache.hpp"

namespace clickgo::nav {

namespace {

// Our clock's seconds are mapped onto mrpt::Clock from this epoch (never 0 = invalid).
constexpr double kMrptEpoch_s = 1.0e9;

mrpt::Clock::time_point toMrptTime(double t_s) {
  return mrpt::Clock::fromDouble(kMrptEpoch_s + t_s);
}

/// The CRobot2NavInterface: cached state in, commands captured (never sent to hardware).
class RobotIf final : public mrpt::nav::CRobot2NavInterface {
 public:
  double t_s = 0.0;
  core::Pose2D pose;
  double v_mps = 0.0, w_radps = 0.0;
  std::vector<Eigen::Vector2d> obstacles;
  double obstacle_z_m = 0.25;
  bool obstacles_valid = false;
  // Captured output of one step.
  bool capture = true;
  bool got_cmd = false;
  double cmd_v = 0.0, cmd_w = 0.0;
  int stops = 0, emergency_stops = 0;
  bool ev_end = false, ev_error = false, ev_blocked = false, ev_cannot_closer = false,
       ev_collision = false;
  double timer_offset_s = 0.0;

  void clearStepOutput() {
    got_cmd = false;
    cmd_v = cmd_w = 0.0;
    stops = emergency_stops = 0;
    ev_end = ev_error = ev_blocked = ev_cannot_closer = ev_collision = false;
  }

  bool getCurrentPoseAndSpeeds(mrpt::math::TPose2D& cur_pose, mrpt::math::TTwist2D& vel_global,
                               mrpt::system::TTimeStamp& timestamp,
                               mrpt::math::TPose2D& cur_odometry, std::string&) override {
    cur_pose = mrpt::math::TPose2D(pose.x_m, pose.y_m, pose.yaw_rad);
    cur_odometry = cur_pose;
    // World-frame twist (pitfall 5).
    vel_global = mrpt::math::TTwist2D(v_mps * std::cos(pose.yaw_rad),
                                      v_mps * std::sin(pose.yaw_rad), w_radps);
    timestamp = toMrptTime(t_s);
    return true;
  }
  bool changeSpeeds(const mrpt::kinematics::CVehicleVelCmd& cmd) override {
    const auto* dd = dynamic_cast<const mrpt::kinematics::CVehicleVelCmd_DiffDriven*>(&cmd);
    if (dd == nullptr)
      return false;
    if (capture) {
      got_cmd = true;
      cmd_v = dd->lin_vel;
      cmd_w = dd->ang_vel;
    }
    return true;
  }
  bool changeSpeedsNOP() override { return true; }
  bool stop(bool emergency) override {
    ++stops;
    if (emergency)
      ++emergency_stops;
    got_cmd = true;
    cmd_v = cmd_w = 0.0;
    return true;
  }
  mrpt::kinematics::CVehicleVelCmd::Ptr getStopCmd() override {
    auto c = std::make_shared<mrpt::kinematics::CVehicleVelCmd_DiffDriven>();
    c->setToStop();
    return c;
  }
  mrpt::kinematics::CVehicleVelCmd::Ptr getEmergencyStopCmd() override { return getStopCmd(); }
  bool startWatchdog(float) override { return true; }
  bool stopWatchdog() override { return true; }
  bool senseObstacles(mrpt::maps::CSimplePointsMap& out, mrpt::system::TTimeStamp& ts) override {
    if (!obstacles_valid)
      return false;
    out.clear();
    out.insertionOptions.minDistBetweenLaserPoints = 0.0f;
    out.reserve(obstacles.size());
    const auto z = static_cast<float>(obstacle_z_m);
    for (const auto& p : obstacles) {
      out.insertPointFast(static_cast<float>(p.x()), static_cast<float>(p.y()), z);
    }
    out.mark_as_modified();
    ts = toMrptTime(t_s);
    return true;
  }
  void sendNavigationStartEvent() override {}
  void sendNavigationEndEvent() override { ev_end = true; }
  void sendWaypointReachedEvent(int, bool) override {}
  void sendNewWaypointTargetEvent(int) override {}
  void sendNavigationEndDueToErrorEvent() override { ev_error = true; }
  void sendWaySeemsBlockedEvent() override { ev_blocked = true; }
  void sendApparentCollisionEvent() override { ev_collision = true; }
  void sendCannotGetCloserToBlockedTargetEvent() override { ev_cannot_closer = true; }
  // Navigation time on our clock (pitfall 7).
  double getNavigationTime() override { return t_s - timer_offset_s; }
  void resetNavigationTimer() override { timer_offset_s = t_s; }
};

std::string readFile(const std::string& path) {
  // A regular file of at most 1 MB, opened without blocking: ConfigError naming it otherwise.
  return core::readConfigFile(path);
}

std::string joinNumbers(const std::vector<double>& v) {
  std::ostringstream os;
  os.precision(9);
  for (std::size_t i = 0; i < v.size(); ++i)
    os << (i ? " " : "") << v[i];
  return os.str();
}

/// The PTG grid cache of this configuration in the user's own cache directory (0700, owned by
/// us: a predictable directory in /tmp could be filled first by another local user), or empty
/// when that directory may not be used (then the grids are built in a private directory).
std::string defaultCacheDir(const std::string& content) {
  const core::UserCacheDir root = core::userCacheDir();
  if (!root.usable) {
    spdlog::warn("PTG cache not used: {}; the navigation grids are rebuilt for this run",
                 root.refusal);
    return {};
  }
  std::ostringstream os;
  os << std::hex << std::hash<std::string>{}(content);
  return root.path + "/ptg/" + os.str();
}

/// A fresh directory only we can open (mkdtemp: random name, mode 0700), or throws.
std::string privateTempDir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "clickgo-ptg-XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) {
    throw std::runtime_error("cannot create a private directory for the PTG grids");
  }
  return tmpl;
}

}  // namespace

struct ReactiveNavigator::Impl {
  RobotIf rif;
  std::unique_ptr<mrpt::nav::CReactiveNavigationSystem> nav;
  NavTuning tuning;
  double ref_distance_m = 6.0;
  bool active = false;
  core::Pose2D final_target;
  core::Pose2D fed_target;
  bool fed_is_final = false;
  int consecutive_exceptions = 0;
  int consecutive_emergency = 0;
  std::string last_exception;
  // plannedPath() of the last log record, computed once per record (the agent asks for it
  // every control cycle, the record only changes when MRPT is called).
  mutable std::vector<core::Pose2D> planned_path;
  mutable bool path_stale = true;

  std::vector<core::Pose2D> pathOfLastRecord() const;

  void feed(const core::Pose2D& target, bool is_final) {
    mrpt::nav::CAbstractNavigator::TNavigationParams np;
    np.target.target_coords = mrpt::math::TPose2D(target.x_m, target.y_m, 0.0);
    np.target.targetAllowedDistance = static_cast<float>(tuning.target_allowed_distance_m);
    np.target.targetIsRelative = false;
    np.target.target_frame_id = "map";
    mrpt::Clock::setSimulatedTime(toMrptTime(rif.t_s));
    path_stale = true;
    nav->navigate(&np);
    fed_target = target;
    fed_is_final = is_final;
  }

  /// The target to feed now: the final target, or a carrot on the straight line to it
  /// within carrot_ratio * ref_distance (pitfall 2).
  std::pair<core::Pose2D, bool> carrot() const {
    const double dx = final_target.x_m - rif.pose.x_m, dy = final_target.y_m - rif.pose.y_m;
    const double d = std::hypot(dx, dy);
    const double limit = tuning.carrot_ratio * ref_distance_m;
    if (d <= limit)
      return {final_target, true};
    core::Pose2D c = final_target;
    c.x_m = rif.pose.x_m + dx * limit / d;
    c.y_m = rif.pose.y_m + dy * limit / d;
    return {c, false};
  }
};

ReactiveNavigator::ReactiveNavigator(const core::RobotConfig& robot, const std::string& ini_path,
                                     const std::string& cache_dir)
    : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  const std::string content = readFile(ini_path);
  // MRPT's ini preprocessor ($eval{}, @define) throws std::runtime_error on a malformed line:
  // a configuration error of this file (exit 2 naming it), not an unexplained failure.
  mrpt::config::CConfigFileMemory cfg;
  try {
    cfg.setContent(content);
  } catch (const std::exception& e) {
    throw core::ConfigError(ini_path, "", std::string("cannot parse the ini: ") + e.what());
  }
  auto require = [&](const std::string& section, const std::string& key) {
    if (!cfg.keyExists(section, key)) {
      throw core::ConfigError(ini_path, section + "." + key, "missing key");
    }
  };
  for (const char* k : {"holonomic_method", "motion_decider_method", "ref_distance"}) {
    require("CAbstractPTGBasedReactive", k);
  }
  require("CReactiveNavigationSystem", "PTG_COUNT");
  auto readTuning = [&](const char* key, double& value) {
    if (!cfg.keyExists("ClickGo", key))
      return;
    const double v = cfg.read_double("ClickGo", key, value);
    if (!std::isfinite(v) || v <= 0.0) {
      throw core::ConfigError(ini_path, std::string("ClickGo.") + key, "must be a positive number");
    }
    value = v;
  };
  readTuning("carrot_ratio", d.tuning.carrot_ratio);
  readTuning("approach_radius_m", d.tuning.approach_radius_m);
  readTuning("target_allowed_distance_m", d.tuning.target_allowed_distance_m);
  readTuning("stuck_timeout_s", d.tuning.stuck_timeout_s);
  readTuning("stuck_progress_m", d.tuning.stuck_progress_m);
  readTuning("clearance_margin_m", d.tuning.clearance_margin_m);
  d.ref_distance_m = cfg.read_double("CAbstractPTGBasedReactive", "ref_distance", 6.0);
  if (!std::isfinite(d.ref_distance_m) || d.ref_distance_m <= 0.5) {
    throw core::ConfigError(ini_path, "CAbstractPTGBasedReactive.ref_distance", "must be > 0.5 m");
  }
  const int ptg_count = cfg.read_int("CReactiveNavigationSystem", "PTG_COUNT", 0);
  if (ptg_count < 1) {
    throw core::ConfigError(ini_path, "CReactiveNavigationSystem.PTG_COUNT", "must be >= 1");
  }
  // Inject footprint and limits from the robot file.
  if (robot.footprint_m.size() < 3) {
    throw core::ConfigError(robot.name, "robot.footprint_m", "needs at least 3 vertices");
  }
  std::vector<double> xs, ys;
  for (const auto& p : robot.footprint_m) {
    xs.push_back(p.x());
    ys.push_back(p.y());
  }
  cfg.write("CReactiveNavigationSystem", "RobotModel_shape2D_xs", joinNumbers(xs));
  cfg.write("CReactiveNavigationSystem", "RobotModel_shape2D_ys", joinNumbers(ys));
  cfg.write("CAbstractPTGBasedReactive", "robotMax_V_mps", robot.max_speed_mps);
  cfg.write("CAbstractPTGBasedReactive", "robotMax_W_degps", robot.max_turn_rate_dps);
  for (int i = 0; i < ptg_count; ++i) {
    const std::string p = "PTG" + std::to_string(i) + "_";
    require("CReactiveNavigationSystem", p + "Type");
    cfg.write("CReactiveNavigationSystem", p + "v_max_mps", robot.max_speed_mps);
    cfg.write("CReactiveNavigationSystem", p + "w_max_dps", robot.max_turn_rate_dps);
  }
  const std::string final_content = cfg.getContent();
  const std::string dir = cache_dir.empty() ? defaultCacheDir(final_content) : cache_dir;

  auto build = [&](const std::string& cache) {
    d.nav = std::make_unique<mrpt::nav::CReactiveNavigationSystem>(d.rif, false, false);
    d.nav->setMinLoggingLevel(mrpt::system::LVL_ERROR);
    d.nav->logging_enable_console_output = false;  // pitfall 12: no console noise
    d.nav->enableKeepLogRecords(true);
    d.nav->loadConfigFile(cfg);
    d.nav->setMinLoggingLevel(mrpt::system::LVL_ERROR);  // loadConfigFile may reset it
    std::error_code ec;
    std::filesystem::create_directories(cache, ec);
    d.nav->params_abstract_ptg_navigator.ptg_cache_files_directory = cache;
    d.nav->initialize();
  };
  mrpt::Clock::setActiveClock(mrpt::Clock::Simulated);
  mrpt::Clock::setSimulatedTime(toMrptTime(0.0));
  // The cache is filled in a private directory, then renamed into place in one step, so
  // that processes starting at the same time (ctest -j) never read a half-written grid.
  const std::string private_dir = dir + ".tmp-" + std::to_string(::getpid()) + "-" +
                                  std::to_string(std::hash<const void*>{}(this));
  try {
    std::error_code ec;
    if (dir.empty()) {  // no trusted cache: build in a private directory, then forget it
      const std::string once = privateTempDir();
      try {
        build(once);
      } catch (...) {
        std::filesystem::remove_all(once, ec);
        throw;
      }
      std::filesystem::remove_all(once, ec);
    } else if (std::filesystem::is_directory(dir, ec)) {
      try {
        build(dir);
      } catch (const core::ConfigError&) {
        throw;
      } catch (const std::exception& first) {
        spdlog::warn("navigator init failed with cache {} ({}); rebuilding", dir, first.what());
        build(private_dir);
      }
    } else {
      build(private_dir);
      std::filesystem::rename(private_dir, dir, ec);  // fails harmlessly if another won
    }
    if (!dir.empty()) {
      std::filesystem::remove_all(private_dir, ec);
    }
  } catch (const core::ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw core::ConfigError(ini_path, "", std::string("navigator configuration: ") + e.what());
  }
  const_cast<mrpt::system::CTimeLogger&>(d.nav->getDelaysTimeLogger()).clear(true);

  // Pitfall 1: compile the exprtk scores once on a target inside PTG0's domain (1 m ahead),
  // with commands ignored, then cancel.
  d.rif.capture = false;
  d.rif.obstacles_valid = true;
  try {
    mrpt::nav::CAbstractNavigator::TNavigationParams np;
    np.target.target_coords = mrpt::math::TPose2D(1.0, 0.0, 0.0);
    np.target.targetIsRelative = false;
    np.target.targetAllowedDistance = 0.1f;
    d.nav->navigate(&np);
    d.rif.t_s += 0.05;
    mrpt::Clock::setSimulatedTime(toMrptTime(d.rif.t_s));
    d.nav->navigationStep();
    d.nav->cancel();
  } catch (const std::exception& e) {
    spdlog::warn("navigator warm-up step failed: {}", e.what());
  }
  d.rif.capture = true;
  d.rif.obstacles_valid = false;
  d.rif.obstacles.clear();
  d.rif.t_s = 0.0;
  d.rif.clearStepOutput();
}

ReactiveNavigator::~ReactiveNavigator() {
  if (impl_ && impl_->nav) {
    const_cast<mrpt::system::CTimeLogger&>(impl_->nav->getDelaysTimeLogger()).clear(true);
  }
}

const NavTuning& ReactiveNavigator::tuning() const {
  return impl_->tuning;
}
double ReactiveNavigator::refDistance() const {
  return impl_->ref_distance_m;
}

void ReactiveNavigator::setState(double now_s, const core::Pose2D& pose, double v_mps,
                                 double w_radps) {
  impl_->rif.t_s = now_s;
  impl_->rif.pose = pose;
  impl_->rif.v_mps = v_mps;
  impl_->rif.w_radps = w_radps;
}

void ReactiveNavigator::setObstacles(const std::vector<Eigen::Vector2d>& points_base, double z_m,
                                     bool valid) {
  impl_->rif.obstacles = points_base;
  impl_->rif.obstacle_z_m = z_m;
  impl_->rif.obstacles_valid = valid;
}

void ReactiveNavigator::navigateTo(const core::Pose2D& target_odom) {
  Impl& d = *impl_;
  d.final_target = target_odom;
  d.active = true;
  d.consecutive_exceptions = 0;
  d.consecutive_emergency = 0;
  try {
    const auto [c, is_final] = d.carrot();
    d.feed(c, is_final);
  } catch (const std::exception& e) {
    d.last_exception = e.what();
  }
}

void ReactiveNavigator::cancel() {
  Impl& d = *impl_;
  d.active = false;
  d.path_stale = true;
  try {
    mrpt::Clock::setSimulatedTime(toMrptTime(d.rif.t_s));
    d.nav->cancel();
  } catch (const std::exception&) {
  }
}

bool ReactiveNavigator::active() const {
  return impl_->active;
}

NavStep ReactiveNavigator::step() {
  Impl& d = *impl_;
  NavStep out;
  if (!d.active)
    return out;
  using State = mrpt::nav::CAbstractNavigator::TState;
  try {
    // Carrot update: re-feed when the carrot moved enough or the carrot was reached.
    const auto [c, is_final] = d.carrot();
    const double moved = std::hypot(c.x_m - d.fed_target.x_m, c.y_m - d.fed_target.y_m);
    const bool idle = d.nav->getCurrentState() == State::IDLE;
    if ((is_final && !d.fed_is_final) || (!is_final && (moved > 0.5 || idle)))
      d.feed(c, is_final);
    d.rif.clearStepOutput();
    mrpt::Clock::setSimulatedTime(toMrptTime(d.rif.t_s));
    d.path_stale = true;
    d.nav->navigationStep();
    d.consecutive_exceptions = 0;
  } catch (const std::exception& e) {
    ++d.consecutive_exceptions;
    d.last_exception = e.what();
  }
  const State state = d.nav->getCurrentState();
  out.apparent_collision = d.rif.ev_collision;
  out.v_mps = d.rif.got_cmd ? d.rif.cmd_v : 0.0;
  out.w_radps = d.rif.got_cmd ? d.rif.cmd_w : 0.0;
  if (!std::isfinite(out.v_mps) || !std::isfinite(out.w_radps))
    out.v_mps = out.w_radps = 0.0;
  d.consecutive_emergency = d.rif.emergency_stops > 0 ? d.consecutive_emergency + 1 : 0;

  auto fail = [&](const std::string& reason) {
    out = NavStep{};
    out.kind = NavStep::Kind::failed;
    out.reason = reason;
    d.active = false;
    d.path_stale = true;
    try {
      d.nav->cancel();  // pitfall 4: stop now, not on the next step
    } catch (const std::exception&) {
    }
    return out;
  };
  if (state == State::NAV_ERROR) {
    const auto& er = d.nav->getErrorReason();
    std::string msg = er.error_msg.empty() ? "navigator error" : er.error_msg;
    if (er.error_code == mrpt::nav::CAbstractNavigator::ERR_CANNOT_REACH_TARGET) {
      msg = "cannot reach the target: " + msg;
    }
    d.nav->resetNavError();
    return fail(msg);
  }
  if (d.rif.ev_cannot_closer)
    return fail("target blocked: the navigator cannot get closer");
  // Pitfall 3: errors inside the step revert to NAVIGATING; detect them ourselves.
  if (d.consecutive_exceptions >= 10)
    return fail("navigator error: " + d.last_exception);
  if (d.consecutive_emergency >= 120) {
    return fail("navigator keeps stopping (sensing or command failure)");
  }
  if (state == State::IDLE && d.fed_is_final && d.rif.ev_end) {
    out.kind = NavStep::Kind::reached;
    out.v_mps = out.w_radps = 0.0;
    d.active = false;
  }
  return out;
}

std::vector<core::Pose2D> ReactiveNavigator::plannedPath() const {
  const Impl& d = *impl_;
  if (!d.active)
    return {};
  if (d.path_stale) {
    d.planned_path = d.pathOfLastRecord();
    d.path_stale = false;
  }
  return d.planned_path;
}

std::vector<core::Pose2D> ReactiveNavigator::Impl::pathOfLastRecord() const {
  std::vector<core::Pose2D> path;
  try {
    mrpt::nav::CLogFileRecord lr;
    nav->getLastLogRecord(lr);
    const int sel = lr.nSelectedPTG;
    if (sel < 0 || sel >= static_cast<int>(lr.infoPerPTG.size()))
      return path;
    const bool nop = sel == static_cast<int>(nav->getPTG_count());
    const int pi = nop ? lr.ptg_index_NOP : sel;
    if (pi < 0 || pi >= static_cast<int>(nav->getPTG_count()))
      return path;
    const auto* ptg = nav->getPTG(static_cast<std::size_t>(pi));
    const auto& info = lr.infoPerPTG[static_cast<std::size_t>(sel)];
    const uint16_t k = nop ? lr.ptg_last_k_NOP : ptg->alpha2index(info.desiredDirection);
    double free_m = ptg->getRefDistance();
    if (k < info.TP_Obstacles.size())
      free_m = info.TP_Obstacles[k] * ptg->getRefDistance();
    const mrpt::poses::CPose2D base(lr.robotPoseLocalization);
    const uint32_t n = ptg->getPathStepCount(k);
    for (uint32_t s = 0; s < n && ptg->getPathDist(k, s) <= free_m; s += 5) {
      const mrpt::poses::CPose2D p = base + mrpt::poses::CPose2D(ptg->getPathPose(k, s));
      path.push_back({p.x(), p.y(), p.phi()});
    }
  } catch (const std::exception&) {
    path.clear();
  }
  return path;
}

}  // namespace clickgo::nav
