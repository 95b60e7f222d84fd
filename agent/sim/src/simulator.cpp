/// @file simulator.cpp
/// @brief The simulator: clock, physics sub-steps, sensor schedule, ground truth.

#include "clickgo/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>

#include "camera_render.hpp"
#include "clickgo/core/robot_config.hpp"
#include "lidar.hpp"
#include "physics.hpp"
#include "scene.hpp"

namespace clickgo::sim {
namespace {

core::Polygon2D placed(const core::Polygon2D& local, const core::Pose2D& pose) {
  core::Polygon2D out;
  out.reserve(local.size());
  for (const auto& p : local) {
    out.push_back(core::transformPoint(pose, p));
  }
  return out;
}

Eigen::Isometry3d worldToBase(const core::Pose2D& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(p.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.x_m, p.y_m, 0.0);
  return t;
}

/// A frame waiting to be taken: rendered lazily, since only the newest one is ever taken.
struct FrameSnapshot {
  std::uint64_t frame_id = 0;
  double stamp_s = 0.0;
  core::Pose2D true_pose;
  core::JointValues configured_joints;
  core::JointValues true_joints;
  std::vector<Eigen::Vector2d> movers_m;
};

/// A mover waits while its next step would come closer than this to the robot.
constexpr double kMoverClearance_m = 0.05;
/// After waiting this long for the robot, a mover turns back.
constexpr double kMoverPatience_s = 2.0;

}  // namespace

struct Simulator::Impl {
  World world;
  core::RobotConfig configured;
  SimOptions options;
  NoiseDraw noise;
  core::CameraIntrinsics true_camera;
  core::CameraRig true_rig;  ///< configured chain and axes with the true intrinsics
  double field_radius = 0.0;
  detail::DriveLimits limits;
  std::vector<detail::Solid> statics;
  mutable std::shared_ptr<const detail::CameraRenderer> renderer;
  mutable std::mutex renderer_mutex;  // lazy construction when render_camera is off

  mutable std::mutex mutex;  // guards everything below
  agent::ManualClock clock;
  std::mt19937_64 lidar_rng;
  detail::Scene scene;                       ///< statics + movers at their current positions
  std::vector<double> mover_walked_m;        ///< distance walked by each mover
  std::vector<Eigen::Vector2d> mover_pos_m;  ///< current position of each mover
  std::vector<double> mover_dir;             ///< +1 walking on, -1 walking back
  std::vector<double> mover_waited_s;        ///< how long each mover has been waiting
  std::vector<double> mover_pause_s;         ///< pause left at an end of the path
  std::vector<bool> mover_touching;          ///< in contact with the robot (one contact)
  core::Pose2D true_pose;
  core::Pose2D odom_pose;  ///< odometry frame = the start pose (starts at 0, 0, 0)
  double v_mps = 0.0, w_radps = 0.0;
  double cmd_v_mps = 0.0, cmd_w_radps = 0.0;
  double odom_v_mps = 0.0, odom_w_radps = 0.0;
  bool collided = false;
  std::optional<CollisionEvent> first_collision;
  std::optional<CollisionEvent> first_moving;  ///< first robot_moving contact
  std::optional<CollisionEvent> first_still;   ///< first robot_still contact
  double path_m = 0.0;
  core::JointValues joints_deg;   ///< commanded = what the agent believes
  std::uint64_t scan_index = 0;   ///< scan k is due at k / lidar_rate_hz
  std::uint64_t frame_index = 0;  ///< frame k is due at k / camera_rate_hz
  std::optional<agent::LidarScan> pending_scan;
  std::optional<FrameSnapshot> pending_frame;

  core::JointValues trueJointsLocked() const {
    core::JointValues out = joints_deg;
    for (auto& [name, value] : out) {
      const auto it = noise.joint_offsets_deg.find(name);
      if (it != noise.joint_offsets_deg.end()) {
        value += it->second;
      }
    }
    return out;
  }

  Eigen::Isometry3d worldToOptical(const core::Pose2D& pose,
                                   const core::JointValues& true_joints) const {
    return worldToBase(pose) * true_rig.baseToOptical(true_joints);
  }

  const detail::CameraRenderer& camera() const {
    std::lock_guard<std::mutex> lock(renderer_mutex);
    if (!renderer) {
      renderer = detail::CameraRenderer::shared(true_camera);
    }
    return *renderer;
  }

  cv::Mat render(const core::Pose2D& pose, const core::JointValues& true_joints,
                 const std::vector<Eigen::Vector2d>& movers_m) const {
    cv::Mat img;
    camera().render(detail::sceneWith(world, statics, movers_m), world.floor_marks,
                    worldToOptical(pose, true_joints), img);
    return img;
  }

  void sampleScan(double t_s) {
    pending_scan =
        detail::castScan(scene, true_pose, configured.lidar, noise.lidar_sigma_m, lidar_rng, t_s);
  }

  void sampleFrame(double t_s) {
    FrameSnapshot f;
    f.frame_id = frame_index;
    f.stamp_s = t_s;
    f.true_pose = true_pose;
    f.configured_joints = joints_deg;
    f.true_joints = trueJointsLocked();
    f.movers_m = mover_pos_m;
    pending_frame = f;
  }

  /// How much of its speed a yielding mover keeps with the robot where it is (1: clear).
  double yieldFactor(std::size_t i, const core::Polygon2D& robot) const {
    const Mover& m = world.movers[i];
    const Eigen::Vector2d pos = mover_pos_m[i];
    Eigen::Vector2d dir = m.positionAtDistance(mover_walked_m[i] + mover_dir[i] * 0.05) - pos;
    if (dir.norm() < 1e-9) {
      return 1.0;
    }
    dir.normalize();
    if ((Eigen::Vector2d(true_pose.x_m, true_pose.y_m) - pos).dot(dir) <= 0.0) {
      return 1.0;  // the robot is beside or behind: walk on
    }
    // Probe circles of radius + kYieldLateral_m pushed ahead: the first that touches the
    // robot at a puts the robot about a + kYieldLateral_m ahead of the person's edge.
    constexpr double kProbeStep_m = 0.05;
    for (double a = 0.0; a + kYieldLateral_m <= kYieldSlow_m + 1e-9; a += kProbeStep_m) {
      if (detail::circleTouchesPolygon(pos + a * dir, m.radius_m + kYieldLateral_m, robot)) {
        const double f = (a + kYieldLateral_m - kYieldStop_m) / (kYieldSlow_m - kYieldStop_m);
        return std::sqrt(std::clamp(f, 0.0, 1.0));  // constant deceleration to the stop
      }
    }
    return 1.0;
  }

  /// Records a contact (the first of each kind is kept); any contact latches collided.
  void recordContact(const CollisionEvent& e) {
    auto& slot = e.kind == ContactKind::robot_moving ? first_moving : first_still;
    if (!slot) {
      slot = e;
    }
    if (!first_collision) {
      first_collision = e;
    }
    collided = true;
  }

  /// A mover that does not yield steps into the robot: who made the contact?
  void moverContact(std::size_t i, const Eigen::Vector2d& at, const core::Polygon2D& robot,
                    double t_s) {
    constexpr double kLook_s = 0.05;
    const core::Polygon2D ahead =
        placed(configured.footprint_m, detail::integrateArc(true_pose, v_mps, w_radps, kLook_s));
    const double r = world.movers[i].radius_m;
    CollisionEvent e;
    e.t_s = t_s;
    e.pose = true_pose;
    e.v_mps = v_mps;
    e.w_radps = w_radps;
    e.what = "mover " + std::to_string(i);
    e.approach_mps =
        (detail::circlePolygonGap(at, r, robot) - detail::circlePolygonGap(at, r, ahead)) / kLook_s;
    e.kind = std::abs(v_mps) > kStillSpeed_mps || e.approach_mps > kApproachSpeed_mps
                 ? ContactKind::robot_moving
                 : ContactKind::robot_still;
    recordContact(e);
  }

  /// Next walked distance of mover i over a step, stopped at an end of its path when it
  /// pauses there (sets *at_end).
  double nextDistance(std::size_t i, double step_m, bool* at_end) const {
    const Mover& m = world.movers[i];
    const double s = mover_walked_m[i];
    double next = s + mover_dir[i] * step_m;
    *at_end = false;
    const double length = m.length_m();
    if (m.pause_s > 0.0 && length > 0.0) {
      if (mover_dir[i] > 0.0) {
        const double end = (std::floor(s / length + 1e-9) + 1.0) * length;
        if (next >= end) {
          next = end;
          *at_end = true;
        }
      } else {
        const double end = (std::ceil(s / length - 1e-9) - 1.0) * length;
        if (next <= end) {
          next = end;
          *at_end = true;
        }
      }
    }
    return next;
  }

  /// Movers walk on (yielding ones slow for the robot) until their next step would touch it.
  void walkMovers(double h) {
    if (world.movers.empty()) {
      return;
    }
    const core::Polygon2D robot = placed(configured.footprint_m, true_pose);
    for (std::size_t i = 0; i < world.movers.size(); ++i) {
      const Mover& m = world.movers[i];
      if (mover_pause_s[i] > 0.0) {
        mover_pause_s[i] -= h;
        continue;
      }
      const double factor = m.yields ? yieldFactor(i, robot) : 1.0;
      bool at_end = false;
      const double next_s = nextDistance(i, factor * m.speed_mps * h, &at_end);
      const Eigen::Vector2d next = m.positionAtDistance(next_s);
      const double clearance = m.yields ? kMoverClearance_m : 0.0;
      const bool blocked = detail::circleTouchesPolygon(next, m.radius_m + clearance, robot);
      if (blocked && !m.yields && !mover_touching[i]) {
        moverContact(i, next, robot, clock.now_s() + h);  // a new contact
      }
      mover_touching[i] = blocked && !m.yields;
      if (!blocked) {
        mover_walked_m[i] = next_s;
        mover_pos_m[i] = next;
        if (at_end) {
          mover_pause_s[i] = m.pause_s;
        }
      }
      const bool waiting = blocked || (factor <= 0.0 && m.speed_mps > 0.0);
      if (!waiting) {
        mover_waited_s[i] = 0.0;
      } else if ((mover_waited_s[i] += h) >= kMoverPatience_s) {
        mover_dir[i] = -mover_dir[i];  // gives up and turns back
        mover_waited_s[i] = 0.0;
      }
    }
    detail::placeMovers(mover_pos_m, scene);
  }

  /// One physics sub-step of h seconds.
  void physics(double h) {
    walkMovers(h);
    v_mps = detail::rampToward(v_mps, cmd_v_mps, limits.max_speed_mps, limits.max_accel_mps2, h);
    w_radps = detail::rampToward(w_radps, cmd_w_radps, limits.max_turn_rate_radps,
                                 limits.max_ang_accel_radps2, h);
    const core::Pose2D next = detail::integrateArc(true_pose, v_mps, w_radps, h);
    if (v_mps != 0.0 || w_radps != 0.0 || !world.movers.empty()) {
      const int contact = detail::firstContact(scene, placed(configured.footprint_m, next));
      if (contact != detail::kNoContact) {
        CollisionEvent e;  // the robot's own step: it moved into it
        e.t_s = clock.now_s() + h;
        e.pose = true_pose;
        e.v_mps = v_mps;
        e.w_radps = w_radps;
        e.kind = ContactKind::robot_moving;
        const auto n_static = static_cast<int>(statics.size());
        e.what = contact == detail::kContactBounds ? "bounds"
                 : contact < n_static              ? "obstacle " + std::to_string(contact)
                                                   : "mover " + std::to_string(contact - n_static);
        if (contact >= n_static) {
          mover_touching[static_cast<std::size_t>(contact - n_static)] = true;  // one contact
        }
        recordContact(e);  // latches; the robot stops where it was
        v_mps = 0.0;
        w_radps = 0.0;
        odom_v_mps = 0.0;
        odom_w_radps = 0.0;
        return;
      }
    }
    const double ds = v_mps * h;
    const double dyaw = w_radps * h;
    true_pose = next;
    path_m += std::abs(ds);
    const double ods = ds * (1.0 + noise.odom_scale_error);
    const double odyaw = dyaw + noise.odom_heading_drift_rad_per_m * std::abs(ds);
    odom_pose = detail::applyIncrement(odom_pose, ods, odyaw);
    odom_v_mps = ods / h;
    odom_w_radps = odyaw / h;
  }
};

Simulator::Simulator(World world, core::RobotConfig configured, SimOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.world = std::move(world);
  s.configured = std::move(configured);
  s.options = options;
  if (!(s.options.physics_dt_s > 0.0) || !(s.options.lidar_rate_hz > 0.0) ||
      !(s.options.camera_rate_hz > 0.0)) {
    throw std::invalid_argument("SimOptions: physics_dt_s and the rates must be > 0");
  }
  std::mt19937_64 rng(s.options.seed);
  s.noise = drawNoise(s.options.noise, s.configured, rng);
  s.lidar_rng.seed(s.options.seed ^ 0x9e3779b97f4a7c15ull);

  s.true_camera = s.configured.camera;
  s.true_camera.fx *= s.noise.fx_scale;
  s.true_camera.fy *= s.noise.fy_scale;
  s.true_camera.cx += s.noise.cx_offset_px;
  s.true_camera.cy += s.noise.cy_offset_px;
  s.true_camera.distortion[0] += s.noise.k1_offset;
  s.true_rig = core::CameraRig(core::KinematicChain(s.configured.chain), s.configured.optical_axes,
                               core::CameraModel(s.true_camera));
  s.field_radius = detail::fieldRadius(s.true_camera);

  s.limits.max_speed_mps = s.configured.max_speed_mps;
  s.limits.max_turn_rate_radps = core::degToRad(s.configured.max_turn_rate_dps);
  s.limits.max_accel_mps2 = s.configured.max_accel_mps2;
  s.limits.max_ang_accel_radps2 = s.configured.max_accel_mps2 / detail::kWheelLever_m;

  for (const Obstacle& o : s.world.obstacles) {
    s.statics.push_back(detail::solidOf(o));
  }
  s.true_pose = s.world.start;
  s.mover_walked_m.assign(s.world.movers.size(), 0.0);
  s.mover_dir.assign(s.world.movers.size(), 1.0);
  s.mover_waited_s.assign(s.world.movers.size(), 0.0);
  s.mover_pause_s.assign(s.world.movers.size(), 0.0);
  s.mover_touching.assign(s.world.movers.size(), false);
  for (const Mover& m : s.world.movers) {
    s.mover_pos_m.push_back(m.positionAtDistance(0.0));
  }
  s.scene = detail::sceneWith(s.world, s.statics, s.mover_pos_m);
  if (detail::polygonCollides(s.scene, placed(s.configured.footprint_m, s.true_pose))) {
    throw core::ConfigError(s.world.file, "start",
                            "the robot's footprint at the start collides with the world");
  }
  s.joints_deg = s.configured.joints_deg;
  for (const auto& name : s.true_rig.chain().jointNames()) {
    s.joints_deg.emplace(name, 0.0);  // a chain joint without a default starts at 0
  }
  if (s.options.render_camera) {
    s.renderer = detail::CameraRenderer::shared(s.true_camera);
  }
  s.sampleScan(0.0);
  s.sampleFrame(0.0);
  s.scan_index = 1;
  s.frame_index = 1;
}

Simulator::~Simulator() = default;

void Simulator::step(double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    return;
  }
  Impl& s = *impl_;
  std::lock_guard<std::mutex> lock(s.mutex);
  const double t_end = s.clock.now_s() + dt_s;
  double t = s.clock.now_s();
  while (t < t_end - 1e-12) {
    const double t_scan = static_cast<double>(s.scan_index) / s.options.lidar_rate_hz;
    const double t_frame = static_cast<double>(s.frame_index) / s.options.camera_rate_hz;
    double t_next = std::min({t + s.options.physics_dt_s, t_end, t_scan, t_frame});
    if (t_next <= t) {
      t_next = std::min(t_end, t + 1e-9);
    }
    s.physics(t_next - t);
    t = t_next;
    s.clock.set(t);
    if (t >= t_scan - 1e-12) {
      s.sampleScan(t_scan);
      ++s.scan_index;
    }
    if (t >= t_frame - 1e-12) {
      s.sampleFrame(t_frame);
      ++s.frame_index;
    }
  }
  s.clock.set(t_end);
}

const agent::Clock& Simulator::clock() const {
  return impl_->clock;
}
double Simulator::time_s() const {
  return impl_->clock.now_s();
}

void Simulator::commandVelocity(double v_mps, double w_radps) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  // Bad input never crashes the base: non-finite commands stop it.
  const bool ok = std::isfinite(v_mps) && std::isfinite(w_radps);
  impl_->cmd_v_mps = ok ? v_mps : 0.0;
  impl_->cmd_w_radps = ok ? w_radps : 0.0;
}

void Simulator::commandJoints(const core::JointValues& joints_deg) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  for (const auto& [name, value] : joints_deg) {
    auto it = impl_->joints_deg.find(name);
    if (it == impl_->joints_deg.end() || !std::isfinite(value)) {
      continue;  // unknown joints and non-finite values are ignored
    }
    double v = value;
    const auto lim = impl_->configured.joint_limits_deg.find(name);
    if (lim != impl_->configured.joint_limits_deg.end()) {
      v = std::clamp(v, lim->second.first, lim->second.second);
    }
    it->second = v;
  }
}

std::optional<agent::OdometrySample> Simulator::latestOdometry() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  agent::OdometrySample o;
  o.stamp_s = impl_->clock.now_s();
  o.pose = impl_->odom_pose;
  o.v_mps = impl_->odom_v_mps;
  o.w_radps = impl_->odom_w_radps;
  return o;
}

std::optional<agent::LidarScan> Simulator::takeScan() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  std::optional<agent::LidarScan> out;
  out.swap(impl_->pending_scan);
  return out;
}

std::optional<agent::CameraFrame> Simulator::takeFrame() {
  std::optional<FrameSnapshot> snap;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    snap.swap(impl_->pending_frame);
  }
  if (!snap) {
    return std::nullopt;
  }
  agent::CameraFrame frame;
  frame.frame_id = snap->frame_id;
  frame.stamp_s = snap->stamp_s;
  frame.joints_deg = snap->configured_joints;
  if (impl_->options.render_camera) {
    frame.bgr = impl_->render(snap->true_pose, snap->true_joints, snap->movers_m);
  }
  return frame;
}

core::JointValues Simulator::joints() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->joints_deg;
}

const World& Simulator::world() const {
  return impl_->world;
}

core::Pose2D Simulator::truePose() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->true_pose;
}

bool Simulator::collided() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->collided;
}

std::optional<CollisionEvent> Simulator::firstCollision() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->first_collision;
}

std::optional<CollisionEvent> Simulator::firstContact(ContactKind kind) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return kind == ContactKind::robot_moving ? impl_->first_moving : impl_->first_still;
}

const char* contactKindName(ContactKind kind) {
  return kind == ContactKind::robot_moving ? "robot_moving" : "robot_still";
}

double Simulator::pathLength_m() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->path_m;
}

const NoiseDraw& Simulator::noise() const {
  return impl_->noise;
}

core::CameraRig Simulator::trueRig() const {
  return impl_->true_rig;
}

core::JointValues Simulator::trueJoints() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->trueJointsLocked();
}

std::optional<core::Pixel> Simulator::truePixelOf(const Eigen::Vector2d& world_point_m) const {
  core::Pose2D pose;
  core::JointValues joints;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    pose = impl_->true_pose;
    joints = impl_->trueJointsLocked();
  }
  return detail::projectWithOpenCv(impl_->true_camera, impl_->field_radius,
                                   impl_->worldToOptical(pose, joints),
                                   {world_point_m.x(), world_point_m.y(), 0.0});
}

cv::Mat Simulator::renderNow() const {
  core::Pose2D pose;
  core::JointValues joints;
  std::vector<Eigen::Vector2d> movers;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    pose = impl_->true_pose;
    joints = impl_->trueJointsLocked();
    movers = impl_->mover_pos_m;
  }
  return impl_->render(pose, joints, movers);
}

std::vector<Eigen::Vector2d> Simulator::moverPositions() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->mover_pos_m;
}

}  // namespace clickgo::sim
