/// @file sim_robot.cpp
/// @brief Ros2SimRobot: the simulator on ROS 2 topics (see sim_robot.hpp).

#include "clickgo/ros2/sim_robot.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <thread>
#include <utility>

#include "convert.hpp"
#include "geometry_msgsPubSubTypes.h"
#include "internal.hpp"
#include "nav_msgsPubSubTypes.h"
#include "sensor_msgsPubSubTypes.h"
#include "std_msgsPubSubTypes.h"

namespace clickgo::ros2 {

namespace {
constexpr double kRadPerDeg = M_PI / 180.0;
constexpr double kMaxStepS = 0.1;      // a stalled real-time loop does not make the robot jump
constexpr double kScheduleEps = 1e-9;  // simulated times are sums of steps: allow rounding

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The stamp as a ROS 2 reader decodes it (the header holds whole nanoseconds).
double onTheWire(double stamp_s) {
  return detail::seconds(detail::rosTime(stamp_s));
}

void checkOptions(const Ros2SimRobotOptions& o) {
  for (const double rate :
       {o.odom_rate_hz, o.joint_states_rate_hz, o.camera_rate_hz, o.lidar_rate_hz}) {
    if (!std::isfinite(rate) || rate <= 0.0 || rate > 1000.0) {
      throw Ros2Error("Ros2SimRobot: stream rates must be in (0, 1000] Hz");
    }
  }
  if (o.jpeg_quality < 1 || o.jpeg_quality > 100) {
    throw Ros2Error("Ros2SimRobot: jpeg_quality must be in 1..100, got " +
                    std::to_string(o.jpeg_quality));
  }
  if (o.stamp_origin_s && !std::isfinite(*o.stamp_origin_s)) {
    throw Ros2Error("Ros2SimRobot: stamp_origin_s must be finite");
  }
}

}  // namespace

struct Ros2SimRobot::Impl {
  Ros2SimRobotOptions options;
  core::RobotConfig robot;
  std::vector<std::string> joint_order;
  std::unique_ptr<sim::Simulator> sim;
  double stamp_origin_s = 0.0;
  std::unique_ptr<Ros2Participant> participant;
  std::unique_ptr<detail::Endpoint> odom, scan, camera, joint_states, cmd_vel, joint_cmd;

  // Real-time mode.
  std::atomic<bool> stopping{false};
  std::mutex wake_mutex;
  std::condition_variable wake;
  std::thread physics_thread, camera_thread;

  // The publishing schedule: used by the physics thread (real time) or step() (stepped).
  std::mutex step_mutex;
  double next_odom_s = 0.0, next_joints_s = 0.0;
  // The camera: used by the camera thread (real time) or step() (stepped).
  std::vector<int> jpeg_params;
  std::vector<std::uint8_t> jpeg, grey_jpeg;
  sensor_msgs::msg::dds_::CompressedImage_ frame_msg;

  // Commands received.
  mutable std::mutex commands_mutex;
  mutable std::condition_variable commands_arrived;
  std::vector<Ros2CommandReceipt> receipts;       ///< ring of kCommandHistory, by index
  std::uint64_t n_velocity = 0, n_joint_cmd = 0;  ///< guarded by commands_mutex

  std::atomic<std::uint64_t> n_odom{0}, n_scans{0}, n_frames{0}, n_joint_states{0};

  double stampOf(double sim_s) const { return stamp_origin_s + sim_s; }

  bool sleepFor(double s) {
    std::unique_lock<std::mutex> lock(wake_mutex);
    return !wake.wait_for(lock, std::chrono::duration<double>(s),
                          [this] { return stopping.load(); });
  }

  /// Publishes the odometry, scan and joint_states due now (after a step of the simulator);
  /// fills their part of `out`.
  void publishDue(Ros2StepOutput& out) {
    const double t = sim->time_s();
    out.time_s = t;
    const double odom_period = 1.0 / options.odom_rate_hz;
    const double joints_period = 1.0 / options.joint_states_rate_hz;
    if (t >= next_odom_s - kScheduleEps) {
      next_odom_s = std::max(next_odom_s + odom_period, t - odom_period);
      if (auto o = sim->latestOdometry()) {
        const double stamp = stampOf(o->stamp_s);
        auto m = detail::toRos(*o, stamp, "odom", "base_link");
        if (odom->write(&m)) {
          ++n_odom;
          out.odometry_stamp_s = onTheWire(stamp);
        }
      }
    }
    if (auto s = sim->takeScan()) {
      const double stamp = stampOf(s->stamp_s);
      auto m = detail::toRos(*s, stamp, "laser", 1.0 / options.lidar_rate_hz);
      if (scan->write(&m)) {
        ++n_scans;
        out.scan_stamp_s = onTheWire(stamp);
      }
    }
    if (t >= next_joints_s - kScheduleEps) {
      next_joints_s = std::max(next_joints_s + joints_period, t - joints_period);
      sensor_msgs::msg::dds_::JointState_ m;
      m.header().stamp(detail::rosTime(stampOf(t)));
      const core::JointValues j = sim->joints();
      for (const auto& name : joint_order) {
        auto it = j.find(name);
        m.name().push_back(name);
        m.position().push_back(it == j.end() ? 0.0 : it->second * kRadPerDeg);
      }
      if (joint_states->write(&m)) {
        ++n_joint_states;
        out.joint_states = true;
      }
    }
  }

  /// JPEG-encodes and publishes a frame (a uniform grey image when it was not rendered).
  /// @return the stamp on the wire, or nullopt when nothing was published.
  std::optional<double> publishFrame(const agent::CameraFrame& f) {
    const std::vector<std::uint8_t>* data = &jpeg;
    try {
      if (f.bgr.empty()) {
        if (grey_jpeg.empty()) {
          const cv::Mat grey(robot.camera.height_px, robot.camera.width_px, CV_8UC3,
                             cv::Scalar(128, 128, 128));
          cv::imencode(".jpg", grey, grey_jpeg, jpeg_params);
        }
        data = &grey_jpeg;
      } else if (!cv::imencode(".jpg", f.bgr, jpeg, jpeg_params)) {
        return std::nullopt;
      }
    } catch (const cv::Exception& e) {
      detail::ros2Log().error("camera: JPEG encoding failed: {}", e.what());
      return std::nullopt;
    }
    if (data->empty()) {
      return std::nullopt;
    }
    const double stamp = stampOf(f.stamp_s);
    frame_msg.header().stamp(detail::rosTime(stamp));
    if (data == &jpeg) {
      frame_msg.data().swap(jpeg);  // no copy; the buffer is reused for the next frame
    } else {
      frame_msg.data() = *data;
    }
    const bool written = camera->write(&frame_msg);
    if (data == &jpeg) {
      frame_msg.data().swap(jpeg);
    }
    if (!written) {
      return std::nullopt;
    }
    ++n_frames;
    return onTheWire(stamp);
  }

  void physicsLoop() {
    auto last = std::chrono::steady_clock::now();
    while (sleepFor(0.004)) {
      const auto now = std::chrono::steady_clock::now();
      const double dt = std::min(std::chrono::duration<double>(now - last).count(), kMaxStepS);
      last = now;
      std::lock_guard<std::mutex> lock(step_mutex);
      sim->step(dt);
      Ros2StepOutput ignored;
      publishDue(ignored);
    }
  }

  void cameraLoop() {
    while (sleepFor(0.005)) {
      if (auto f = sim->takeFrame()) {
        publishFrame(*f);
      }
    }
  }

  void onVelocity(const geometry_msgs::msg::dds_::Twist_& t) {
    const double received = steadyNow();
    sim->commandVelocity(t.linear().x(), t.angular().z());  // non-finite = stop
    {
      // Counted once applied: a lockstep caller that saw the count steps with the command.
      std::lock_guard<std::mutex> lock(commands_mutex);
      Ros2CommandReceipt& r = receipts[n_velocity % kCommandHistory];
      r.index = n_velocity;
      r.received_steady_s = received;
      r.v_mps = t.linear().x();
      r.w_radps = t.angular().z();
      ++n_velocity;
    }
    commands_arrived.notify_all();
  }

  void onJoints(const std_msgs::msg::dds_::Float64MultiArray_& m) {
    if (m.data().size() != joint_order.size()) {
      detail::ros2Log().warn("position_controller/commands: {} values for {} joints: ignored",
                             m.data().size(), joint_order.size());
      return;
    }
    core::JointValues deg;
    for (std::size_t i = 0; i < m.data().size(); ++i) {
      deg[joint_order[i]] = m.data()[i] / kRadPerDeg;  // clamped by the simulator
    }
    sim->commandJoints(deg);
    {
      std::lock_guard<std::mutex> lock(commands_mutex);
      ++n_joint_cmd;
    }
    commands_arrived.notify_all();
  }

  bool waitForCount(const std::uint64_t& counter, std::uint64_t count, double timeout_s) const {
    std::unique_lock<std::mutex> lock(commands_mutex);
    const double wait_s = std::isfinite(timeout_s) ? std::clamp(timeout_s, 0.0, 1e6) : 0.0;
    return commands_arrived.wait_for(lock, std::chrono::duration<double>(wait_s),
                                     [&] { return counter >= count; });
  }
};

Ros2SimRobot::Ros2SimRobot(const Ros2SimRobotOptions& options) : impl_(std::make_unique<Impl>()) {
  namespace dds = eprosima::fastdds::dds;
  namespace sm = sensor_msgs::msg::dds_;
  auto& d = *impl_;
  checkOptions(options);
  d.options = options;
  d.options.world.reset();  // moved into the simulator below
  d.robot = options.robot ? *options.robot : core::loadRobotConfig(options.robot_file);
  for (const auto& row : d.robot.chain) {
    if (row.joint) {
      d.joint_order.push_back(*row.joint);
    }
  }
  sim::World world = options.world ? *options.world : sim::loadWorld(options.world_file);
  sim::SimOptions so = options.sim;
  so.lidar_rate_hz = options.lidar_rate_hz;
  so.camera_rate_hz = options.camera_rate_hz;
  try {
    d.sim = std::make_unique<sim::Simulator>(std::move(world), d.robot, so);
  } catch (const std::invalid_argument& e) {
    throw Ros2Error(std::string("Ros2SimRobot: ") + e.what());
  }
  d.jpeg_params = {cv::IMWRITE_JPEG_QUALITY, options.jpeg_quality};
  d.frame_msg.format("bgr8; jpeg compressed bgr8");
  d.frame_msg.header().frame_id("camera_optical_frame");
  d.receipts.resize(kCommandHistory);

  d.participant = std::make_unique<Ros2Participant>(options.ros2);
  const auto& core = d.participant->core();
  auto topic = [&](const char* name) { return d.participant->topicName(name); };
  d.odom = detail::Endpoint::writer(
      core, topic("odom"), dds::TypeSupport(new nav_msgs::msg::dds_::Odometry_PubSubType()), false,
      false);
  d.scan = detail::Endpoint::writer(core, topic("scan"),
                                    dds::TypeSupport(new sm::LaserScan_PubSubType()), false, true);
  d.camera =
      detail::Endpoint::writer(core, topic("image_raw/compressed"),
                               dds::TypeSupport(new sm::CompressedImage_PubSubType()), false, true);
  d.joint_states = detail::Endpoint::writer(
      core, topic("joint_states"), dds::TypeSupport(new sm::JointState_PubSubType()), false, false);
  Impl* self = impl_.get();
  d.cmd_vel = detail::Endpoint::reader(
      core, topic("cmd_vel"), dds::TypeSupport(new geometry_msgs::msg::dds_::Twist_PubSubType()),
      true, false, [self](void* sample) {
        self->onVelocity(*static_cast<geometry_msgs::msg::dds_::Twist_*>(sample));
      });
  d.joint_cmd = detail::Endpoint::reader(
      core, topic("position_controller/commands"),
      dds::TypeSupport(new std_msgs::msg::dds_::Float64MultiArray_PubSubType()), true, false,
      [self](void* sample) {
        self->onJoints(*static_cast<std_msgs::msg::dds_::Float64MultiArray_*>(sample));
      });
  // Simulated time 0 is now, when the physics starts (not before the participant was made:
  // that took tens of milliseconds, and every stamp would have been as much in the past).
  d.stamp_origin_s = options.stamp_origin_s ? *options.stamp_origin_s : detail::systemNow();
  if (!options.stepped) {
    d.physics_thread = std::thread([self] { self->physicsLoop(); });
    d.camera_thread = std::thread([self] { self->cameraLoop(); });
  }
}

Ros2SimRobot::~Ros2SimRobot() {
  auto& d = *impl_;
  {
    std::lock_guard<std::mutex> lock(d.wake_mutex);
    d.stopping = true;
  }
  d.wake.notify_all();
  if (d.physics_thread.joinable()) {
    d.physics_thread.join();
  }
  if (d.camera_thread.joinable()) {
    d.camera_thread.join();
  }
  // The readers' callbacks use the simulator: the participant (and its entities) goes first.
  d.participant.reset();
  d.cmd_vel.reset();
  d.joint_cmd.reset();
}

const core::RobotConfig& Ros2SimRobot::robot() const {
  return impl_->robot;
}

const std::vector<std::string>& Ros2SimRobot::jointOrder() const {
  return impl_->joint_order;
}

core::Pose2D Ros2SimRobot::truePose() const {
  return impl_->sim->truePose();
}

Ros2SimRobotCounts Ros2SimRobot::counts() const {
  const auto& d = *impl_;
  Ros2SimRobotCounts c{
      d.n_odom.load(), d.n_scans.load(), d.n_frames.load(), d.n_joint_states.load(), 0, 0};
  std::lock_guard<std::mutex> lock(d.commands_mutex);
  c.velocity_commands = d.n_velocity;
  c.joint_commands = d.n_joint_cmd;
  return c;
}

bool Ros2SimRobot::stepped() const {
  return impl_->options.stepped;
}

double Ros2SimRobot::stampOrigin_s() const {
  return impl_->stamp_origin_s;
}

Ros2StepOutput Ros2SimRobot::step(double dt_s) {
  auto& d = *impl_;
  if (!d.options.stepped) {
    throw Ros2Error("Ros2SimRobot::step: the robot runs in real time (options.stepped is false)");
  }
  std::lock_guard<std::mutex> lock(d.step_mutex);
  Ros2StepOutput out;
  if (!std::isfinite(dt_s) || dt_s < 0.0) {
    out.time_s = d.sim->time_s();
    return out;
  }
  d.sim->step(dt_s);
  d.publishDue(out);
  if (auto f = d.sim->takeFrame()) {
    if ((out.frame_stamp_s = d.publishFrame(*f))) {
      out.frame_id = f->frame_id;
    }
  }
  return out;
}

sim::Simulator& Ros2SimRobot::simulator() {
  return *impl_->sim;
}

const sim::Simulator& Ros2SimRobot::simulator() const {
  return *impl_->sim;
}

std::vector<Ros2CommandReceipt> Ros2SimRobot::velocityCommandsSince(
    std::uint64_t first_index) const {
  const auto& d = *impl_;
  std::lock_guard<std::mutex> lock(d.commands_mutex);
  const std::uint64_t kept_from =
      d.n_velocity > kCommandHistory ? d.n_velocity - kCommandHistory : 0;
  std::vector<Ros2CommandReceipt> out;
  for (std::uint64_t i = std::max(first_index, kept_from); i < d.n_velocity; ++i) {
    out.push_back(d.receipts[i % kCommandHistory]);
  }
  return out;
}

bool Ros2SimRobot::waitForVelocityCommands(std::uint64_t count, double timeout_s) const {
  return impl_->waitForCount(impl_->n_velocity, count, timeout_s);
}

bool Ros2SimRobot::waitForJointCommands(std::uint64_t count, double timeout_s) const {
  return impl_->waitForCount(impl_->n_joint_cmd, count, timeout_s);
}

}  // namespace clickgo::ros2
