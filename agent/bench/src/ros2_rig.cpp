/// @file ros2_rig.cpp
/// @brief The ROS 2 rig of clickgo-bench (see ros2_rig.hpp).

#include "clickgo/bench/ros2_rig.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "clickgo/hardware/hardware_driver.hpp"
#include "clickgo/ros2/drivers.hpp"
#include "clickgo/ros2/participant.hpp"
#include "clickgo/ros2/sim_robot.hpp"

namespace clickgo::bench {

namespace {

using Steady = std::chrono::steady_clock;

/// Waits until pred() or timeout_s; @return pred().
template <typename Pred>
bool waitFor(Pred pred, double timeout_s) {
  const auto end = Steady::now() + std::chrono::duration<double>(timeout_s);
  while (!pred()) {
    if (Steady::now() >= end) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  return true;
}

class Ros2Rig final : public TrialRig {
 public:
  Ros2Rig(const sim::World& world, const core::RobotConfig& robot, sim::SimOptions sim_options,
          const Ros2RigOptions& o)
      : options_(o) {
    const std::string ns =
        o.namespace_.empty() ? "clickgo_bench_" + std::to_string(getpid()) : o.namespace_;
    ros2::Ros2SimRobotOptions r;
    r.robot = robot;
    r.world = world;
    sim_options.render_camera = true;  // the images cross the wire, as a camera's do
    r.sim = sim_options;
    r.stepped = true;
    r.stamp_origin_s = 0.0;  // header stamps in simulated seconds: the sensor clock's
    r.ros2.domain_id = o.domain_id;
    r.ros2.namespace_ = ns;
    r.ros2.loopback_only = o.loopback_only;
    r.ros2.participant_name = "clickgo_bench_robot";
    robot_ = std::make_unique<ros2::Ros2SimRobot>(r);

    ros2::Ros2Options a = r.ros2;
    a.participant_name = "clickgo_bench_agent";
    auto participant = std::make_shared<ros2::Ros2Participant>(a);
    hardware::HardwareParts parts;
    parts.owner = participant;
    auto base = std::make_unique<ros2::Ros2Base>(*participant);
    auto lidar = std::make_unique<ros2::Ros2Lidar>(
        *participant,
        core::Pose2D{robot.lidar.x_m, robot.lidar.y_m, robot.lidar.yaw_deg * M_PI / 180.0},
        robot.lidar.z_m);
    auto camera = std::make_unique<ros2::Ros2Camera>(*participant);
    base_ = base.get();
    lidar_ = lidar.get();
    camera_ = camera.get();
    parts.base = std::move(base);
    parts.lidar = std::move(lidar);
    parts.camera = std::move(camera);
    parts.joints = std::make_unique<hardware::FixedJoints>(robot.joints_deg);
    driver_ =
        std::make_unique<hardware::HardwareDriver>(std::move(parts), robot_->simulator().clock());
    if (!waitFor([this] { return base_->matchedCommandReaders() > 0; }, o.discovery_timeout_s)) {
      throw std::runtime_error(
          "clickgo-bench --via ros2: the simulated ROS 2 robot and the "
          "drivers did not discover each other on domain " +
          std::to_string(o.domain_id));
    }
    // The robot's best-effort writers match our readers a moment after our writer matched
    // its reader; what they publish before is lost.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }

  ~Ros2Rig() override {
    driver_.reset();  // the agent's participant first, then the robot's
    robot_.reset();
  }

  sim::Simulator& simulator() override { return robot_->simulator(); }
  agent::RobotDriver& driver() override { return *driver_; }
  const agent::Clock& sensorClock() override { return robot_->simulator().clock(); }
  bool framesCarryImages() const override { return true; }
  std::uint64_t samplesLost() const override { return lost_; }

  void step(double dt_s) override {
    const ros2::Ros2StepOutput out = robot_->step(dt_s);
    if (out.odometry_stamp_s) {
      const double stamp = *out.odometry_stamp_s;
      awaitSample([&] {
        const auto o = base_->latestOdometry();
        return o && o->stamp_s >= stamp;
      });
    }
    if (out.scan_stamp_s) {
      const std::uint64_t want = ++scans_;
      awaitCount([&] { return lidar_->stats().samples + scans_lost_; }, want, scans_lost_);
    }
    if (out.frame_stamp_s) {
      const std::uint64_t want = ++frames_;
      awaitCount([&] { return camera_->decodedFrames() + camera_->refused() + frames_lost_; }, want,
                 frames_lost_);
    }
  }

  void commandsSent(std::uint64_t count) override {
    if (!robot_->waitForVelocityCommands(count - commands_lost_, options_.sample_timeout_s)) {
      ++commands_lost_;  // reliable: not expected; the next wait is for one fewer
      ++lost_;
    }
  }

 private:
  template <typename Pred>
  void awaitSample(Pred arrived) {
    if (!waitFor(arrived, options_.sample_timeout_s)) {
      ++lost_;
    }
  }
  template <typename Count>
  void awaitCount(Count count, std::uint64_t want, std::uint64_t& stream_lost) {
    if (!waitFor([&] { return count() >= want; }, options_.sample_timeout_s)) {
      const std::uint64_t have = count();
      stream_lost += want - have;
      lost_ += want - have;
    }
  }

  Ros2RigOptions options_;
  std::unique_ptr<ros2::Ros2SimRobot> robot_;
  std::unique_ptr<hardware::HardwareDriver> driver_;
  ros2::Ros2Base* base_ = nullptr;
  ros2::Ros2Lidar* lidar_ = nullptr;
  ros2::Ros2Camera* camera_ = nullptr;
  std::uint64_t scans_ = 0, frames_ = 0;
  std::uint64_t scans_lost_ = 0, frames_lost_ = 0, commands_lost_ = 0, lost_ = 0;
};

}  // namespace

RigFactory ros2Rig(const Ros2RigOptions& options) {
  return [options](const sim::World& world, const core::RobotConfig& robot,
                   const sim::SimOptions& sim_options) -> std::unique_ptr<TrialRig> {
    return std::make_unique<Ros2Rig>(world, robot, sim_options, options);
  };
}

}  // namespace clickgo::bench
