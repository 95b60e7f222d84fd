/// @file sim_robot.cpp
/// @brief Ros2SimRobot: the simulator on ROS 2 topics (see sim_robot.hpp).

#include "clickgo/ros2/sim_robot.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <opencv2/imgcodecs.hpp>
#include <thread>
#include <utility>

#include "clickgo/sim/simulator.hpp"
#include "clickgo/sim/world.hpp"
#include "convert.hpp"
#include "geometry_msgsPubSubTypes.h"
#include "internal.hpp"
#include "nav_msgsPubSubTypes.h"
#include "sensor_msgsPubSubTypes.h"
#include "std_msgsPubSubTypes.h"

namespace clickgo::ros2 {

namespace {
constexpr double kRadPerDeg = M_PI / 180.0;
constexpr double kMaxStepS = 0.1;  // a stalled loop does not make the robot jump
}  // namespace

struct Ros2SimRobot::Impl {
  Ros2SimRobotOptions options;
  core::RobotConfig robot;
  std::vector<std::string> joint_order;
  std::unique_ptr<sim::Simulator> sim;
  double system_at_sim_zero = 0.0;
  std::unique_ptr<Ros2Participant> participant;
  std::unique_ptr<detail::Endpoint> odom, scan, camera, joint_states, cmd_vel, joint_cmd;

  std::atomic<bool> stopping{false};
  std::mutex wake_mutex;
  std::condition_variable wake;
  std::thread physics_thread, camera_thread;

  std::atomic<std::uint64_t> n_odom{0}, n_scans{0}, n_frames{0}, n_joint_states{0},
      n_velocity{0}, n_joint_cmd{0};

  double stampOf(double sim_s) const { return system_at_sim_zero + sim_s; }

  bool sleepFor(double s) {
    std::unique_lock<std::mutex> lock(wake_mutex);
    return !wake.wait_for(lock, std::chrono::duration<double>(s), [this] { return stopping.load(); });
  }

  void physicsLoop() {
    auto last = std::chrono::steady_clock::now();
    double next_odom = 0.0, next_joints = 0.0;
    const double odom_period = 1.0 / options.odom_rate_hz;
    const double joints_period = 1.0 / options.joint_states_rate_hz;
    while (sleepFor(0.004)) {
      const auto now = std::chrono::steady_clock::now();
      const double dt = std::min(std::chrono::duration<double>(now - last).count(), kMaxStepS);
      last = now;
      sim->step(dt);
      const double t = sim->time_s();
      if (t >= next_odom) {
        next_odom = std::max(next_odom + odom_period, t - odom_period);
        if (auto o = sim->latestOdometry()) {
          auto m = detail::toRos(*o, stampOf(o->stamp_s), "odom", "base_link");
          if (odom->write(&m)) {
            ++n_odom;
          }
        }
      }
      if (auto s = sim->takeScan()) {
        auto m = detail::toRos(*s, stampOf(s->stamp_s), "laser", 1.0 / options.lidar_rate_hz);
        if (scan->write(&m)) {
          ++n_scans;
        }
      }
      if (t >= next_joints) {
        next_joints = std::max(next_joints + joints_period, t - joints_period);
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
        }
      }
    }
  }

  void cameraLoop() {
    const std::vector<int> params{cv::IMWRITE_JPEG_QUALITY, options.jpeg_quality};
    sensor_msgs::msg::dds_::CompressedImage_ m;
    m.format("bgr8; jpeg compressed bgr8");
    m.header().frame_id("camera_optical_frame");
    std::vector<std::uint8_t> jpeg;
    while (sleepFor(0.005)) {
      auto f = sim->takeFrame();
      if (!f || f->bgr.empty()) {
        continue;
      }
      try {
        if (!cv::imencode(".jpg", f->bgr, jpeg, params)) {
          continue;
        }
      } catch (const cv::Exception& e) {
        detail::ros2Log().error("camera: JPEG encoding failed: {}", e.what());
        continue;
      }
      m.header().stamp(detail::rosTime(stampOf(f->stamp_s)));
      m.data().swap(jpeg);
      if (camera->write(&m)) {
        ++n_frames;
      }
      m.data().swap(jpeg);
    }
  }
};

Ros2SimRobot::Ros2SimRobot(const Ros2SimRobotOptions& options) : impl_(std::make_unique<Impl>()) {
  namespace dds = eprosima::fastdds::dds;
  namespace sm = sensor_msgs::msg::dds_;
  auto& d = *impl_;
  d.options = options;
  for (const double rate : {options.odom_rate_hz, options.joint_states_rate_hz,
                            options.camera_rate_hz, options.lidar_rate_hz}) {
    if (!std::isfinite(rate) || rate <= 0.0 || rate > 1000.0) {
      throw Ros2Error("Ros2SimRobot: stream rates must be in (0, 1000] Hz");
    }
  }
  d.robot = core::loadRobotConfig(options.robot_file);
  for (const auto& row : d.robot.chain) {
    if (row.joint) {
      d.joint_order.push_back(*row.joint);
    }
  }
  sim::SimOptions so;
  so.lidar_rate_hz = options.lidar_rate_hz;
  so.camera_rate_hz = options.camera_rate_hz;
  d.sim = std::make_unique<sim::Simulator>(sim::loadWorld(options.world_file), d.robot, so);
  d.system_at_sim_zero = detail::systemNow();

  d.participant = std::make_unique<Ros2Participant>(options.ros2);
  const auto& core = d.participant->core();
  auto topic = [&](const char* name) { return d.participant->topicName(name); };
  d.odom = detail::Endpoint::writer(core, topic("odom"),
                                    dds::TypeSupport(new nav_msgs::msg::dds_::Odometry_PubSubType()),
                                    false, false);
  d.scan = detail::Endpoint::writer(core, topic("scan"),
                                    dds::TypeSupport(new sm::LaserScan_PubSubType()), false, true);
  d.camera = detail::Endpoint::writer(core, topic("image_raw/compressed"),
                                      dds::TypeSupport(new sm::CompressedImage_PubSubType()),
                                      false, true);
  d.joint_states = detail::Endpoint::writer(core, topic("joint_states"),
                                            dds::TypeSupport(new sm::JointState_PubSubType()),
                                            false, false);
  Impl* self = impl_.get();
  d.cmd_vel = detail::Endpoint::reader(
      core, topic("cmd_vel"), dds::TypeSupport(new geometry_msgs::msg::dds_::Twist_PubSubType()),
      true, false, [self](void* sample) {
        const auto& t = *static_cast<geometry_msgs::msg::dds_::Twist_*>(sample);
        self->sim->commandVelocity(t.linear().x(), t.angular().z());  // non-finite = stop
        ++self->n_velocity;
      });
  d.joint_cmd = detail::Endpoint::reader(
      core, topic("position_controller/commands"),
      dds::TypeSupport(new std_msgs::msg::dds_::Float64MultiArray_PubSubType()), true, false,
      [self](void* sample) {
        const auto& m = *static_cast<std_msgs::msg::dds_::Float64MultiArray_*>(sample);
        if (m.data().size() != self->joint_order.size()) {
          detail::ros2Log().warn("position_controller/commands: {} values for {} joints: ignored",
                                 m.data().size(), self->joint_order.size());
          return;
        }
        core::JointValues deg;
        for (std::size_t i = 0; i < m.data().size(); ++i) {
          deg[self->joint_order[i]] = m.data()[i] / kRadPerDeg;  // clamped by the simulator
        }
        self->sim->commandJoints(deg);
        ++self->n_joint_cmd;
      });
  d.physics_thread = std::thread([self] { self->physicsLoop(); });
  d.camera_thread = std::thread([self] { self->cameraLoop(); });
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
  return {d.n_odom.load(), d.n_scans.load(), d.n_frames.load(), d.n_joint_states.load(),
          d.n_velocity.load(), d.n_joint_cmd.load()};
}

}  // namespace clickgo::ros2
