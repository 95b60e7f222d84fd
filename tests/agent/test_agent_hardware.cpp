// The agent on a real robot's streams (HardwareDriver), with fake sources standing in for the
// ROS 2 base, the lidar and the camera: it drives the base, and a stream that stops stops the
// robot with the stream's cause.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <sstream>
#include <thread>

#include "agent_test_util.hpp"
#include "clickgo/core/robot_config.hpp"
#include "clickgo/service/agent_service.hpp"
#include "clickgo/service/console_client.hpp"
#include "clickgo/transport/messages.hpp"

namespace clickgo::service {
namespace {

double wallNow() {
  return transport::wireNow_s();
}

/// Counts a stream's arrivals like a real source.
struct Arrivals {
  std::mutex m;
  agent::StreamStats stats;
  void arrived() {
    std::lock_guard<std::mutex> lock(m);
    const double now = wallNow();
    if (stats.last_local_s) {
      stats.rate_hz = 1.0 / std::max(1e-3, now - *stats.last_local_s);
    }
    stats.last_local_s = now;
    ++stats.samples;
  }
  agent::StreamStats get() {
    std::lock_guard<std::mutex> lock(m);
    return stats;
  }
};

/// A base whose odometry arrives (when alive) each time the agent asks for it.
class FakeBase final : public agent::BaseDriver {
 public:
  std::atomic<bool> alive{true};
  std::atomic<double> last_v{0.0};
  std::atomic<int> commands{0};
  void commandVelocity(double v_mps, double /*w*/) override {
    last_v.store(v_mps);
    commands.fetch_add(1);
  }
  std::optional<agent::OdometrySample> latestOdometry() override {
    if (alive.load()) {
      sample_.stamp_s = wallNow();
      arrivals_.arrived();
    }
    if (arrivals_.get().samples == 0) {
      return std::nullopt;
    }
    return sample_;
  }
  agent::StreamStats odometryStats() const override {
    return const_cast<Arrivals&>(arrivals_).get();
  }

 private:
  agent::OdometrySample sample_;
  Arrivals arrivals_;
};

class FakeLidar final : public agent::LidarSource {
 public:
  std::optional<agent::LidarScan> takeScan() override {
    const double now = wallNow();
    if (now - last_s_ < 0.1) {
      return std::nullopt;
    }
    last_s_ = now;
    arrivals_.arrived();
    agent::LidarScan s;
    s.stamp_s = now;
    s.angle_min_rad = -3.14159;
    s.angle_increment_rad = 2 * 3.14159 / 360;
    s.ranges_m.assign(360, 5.0f);  // a round room, 5 m away
    return s;
  }
  agent::StreamStats stats() const override { return const_cast<Arrivals&>(arrivals_).get(); }

 private:
  double last_s_ = 0.0;
  Arrivals arrivals_;
};

class FakeCamera final : public agent::CameraSource {
 public:
  std::atomic<bool> alive{true};
  std::optional<agent::CameraFrame> takeFrame() override {
    const double now = wallNow();
    if (!alive.load() || now - last_s_ < 1.0 / 30) {
      return std::nullopt;
    }
    last_s_ = now;
    arrivals_.arrived();
    agent::CameraFrame f;
    f.frame_id = ++id_;
    f.stamp_s = now;
    f.bgr = cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
    return f;
  }
  agent::StreamStats stats() const override { return const_cast<Arrivals&>(arrivals_).get(); }

 private:
  double last_s_ = 0.0;
  std::uint64_t id_ = 0;
  Arrivals arrivals_;
};

class AgentHardware : public ::testing::Test {
 protected:
  void SetUp() override {
    options_ = test::agentOptions();
    options_.log_json = true;
    const auto robot = core::loadRobotConfig(options_.robot_file);
    auto base = std::make_unique<FakeBase>();
    auto camera = std::make_unique<FakeCamera>();
    base_ = base.get();
    camera_ = camera.get();
    hardware::HardwareParts parts;
    parts.base = std::move(base);
    parts.lidar = std::make_unique<FakeLidar>();
    parts.camera = std::move(camera);
    parts.joints = std::make_unique<hardware::FixedJoints>(robot.joints_deg);
    agent_ = std::make_unique<AgentService>(options_, log_, std::move(parts));
    agent_->start();
    ConsoleClientOptions c;
    c.domain_id = options_.domain_id;
    c.robot_id = options_.robot_id;
    c.loopback_only = true;
    c.lease_duration_s = 1.0;
    client_ = std::make_unique<ConsoleClient>(c);
    ASSERT_GE(test::waitUntil([&] { return agent_->snapshot().link == "up"; }, 15.0), 0.0)
        << log_.str();
  }
  void TearDown() override {
    client_.reset();
    agent_->stop();
    agent_.reset();
  }
  AgentOptions options_;
  std::stringstream log_;
  FakeBase* base_ = nullptr;
  FakeCamera* camera_ = nullptr;
  std::unique_ptr<AgentService> agent_;
  std::unique_ptr<ConsoleClient> client_;
};

TEST_F(AgentHardware, TheJoystickDrivesTheBaseAndAnExplicitZeroFollows) {
  transport::VideoFrame frame;
  ASSERT_TRUE(client_->waitForFrame(5.0, &frame)) << "frames of the camera source are published";
  EXPECT_EQ(frame.width_px, 640);
  client_->startJoystick(0.25, 0.0);
  EXPECT_GE(test::waitUntil([&] { return base_->last_v.load() > 0.1; }, 5.0), 0.0);
  client_->stopJoystick();
  EXPECT_GE(test::waitUntil([&] { return base_->last_v.load() == 0.0; }, 1.0), 0.0);
  const int before = base_->commands.load();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_GT(base_->commands.load(), before) << "a standing robot is sent zeros";
}

TEST_F(AgentHardware, SilentOdometryStopsTheRobot) {
  client_->startJoystick(0.25, 0.0);
  ASSERT_GE(test::waitUntil([&] { return base_->last_v.load() > 0.1; }, 5.0), 0.0);
  base_->alive.store(false);
  const double t0 = test::steadyNow();
  ASSERT_GE(test::waitUntil([&] { return base_->last_v.load() == 0.0; }, 2.0), 0.0);
  EXPECT_LE(test::steadyNow() - t0, 0.25 + 0.1 + 0.05);
  EXPECT_EQ(agent_->snapshot().stop_cause, "odometry_stale");
  client_->stopJoystick();
}

TEST_F(AgentHardware, ASilentCameraRefusesClicks) {
  transport::VideoFrame frame;
  ASSERT_TRUE(client_->waitForFrame(5.0, &frame));
  camera_->alive.store(false);
  std::this_thread::sleep_for(std::chrono::milliseconds(1300));
  EXPECT_NE(log_.str().find("\"camera_stale\""), std::string::npos) << log_.str();
  client_->sendGoal(5, frame.frame_id, 320, 400);
  EXPECT_TRUE(client_->waitForStatus(
      [](const transport::NavStatus& s) { return s.refusal == "stale_frame"; }, 3.0));
}

}  // namespace
}  // namespace clickgo::service
