#pragma once
/// @file hardware_driver.hpp
/// @brief A real robot as one RobotDriver: a base, a lidar, a camera and the camera joints,
/// each from its own source (the hardware file), plus what a robot service needs of them —
/// the start-up report and the staleness of each stream.
///
/// Stamps are system-clock seconds (the sources' capture and header stamps); the agent runs
/// its navigation on the same clock.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "clickgo/agent/clock.hpp"
#include "clickgo/agent/robot_driver.hpp"
#include "clickgo/agent/streams.hpp"

namespace clickgo::hardware {

struct HardwareParts {
  /// What the parts need alive (e.g. the ROS 2 participant); destroyed after them.
  std::shared_ptr<void> owner;
  std::unique_ptr<agent::BaseDriver> base;
  std::unique_ptr<agent::LidarSource> lidar;
  std::unique_ptr<agent::CameraSource> camera;
  std::unique_ptr<agent::JointsDriver> joints;
};

/// @brief Joints that do not move: the robot file's camera.joints_deg.
class FixedJoints final : public agent::JointsDriver {
 public:
  explicit FixedJoints(core::JointValues joints_deg) : joints_(std::move(joints_deg)) {}
  void commandJoints(const core::JointValues& /*joints_deg*/) override {}
  core::JointValues joints() const override { return joints_; }

 private:
  core::JointValues joints_;
};

/// @brief How long each stream may be silent (the robot service's rules).
struct StaleLimits {
  double odometry_s = 0.25;
  double lidar_s = 0.5;
  double camera_s = 1.0;
};

/// @brief What the start-up check found.
struct StreamReport {
  bool ok = false;
  std::string line;     ///< "odom 50.0 Hz, scan 7.9 Hz, camera 30.0 fps 640x480"
  std::string missing;  ///< "odometry", "scan" or "camera" when not ok (the first missing)
  double odom_hz = 0.0, scan_hz = 0.0, camera_fps = 0.0;
  int camera_width_px = 0, camera_height_px = 0;
};

class HardwareDriver final : public agent::RobotDriver {
 public:
  /// @param clock the system clock (staleness)
  HardwareDriver(HardwareParts parts, const agent::Clock& clock, StaleLimits limits = {});

  void commandVelocity(double v_mps, double w_radps) override;
  void commandJoints(const core::JointValues& joints_deg) override;
  std::optional<agent::OdometrySample> latestOdometry() override;
  std::optional<agent::LidarScan> takeScan() override;
  /// The frame with the joints at the time it is taken (fixed joints: exact).
  std::optional<agent::CameraFrame> takeFrame() override;
  core::JointValues joints() const override;

  /// @brief The streams now: every one has delivered at least two samples (a rate), or which
  /// is missing.
  StreamReport report() const;
  bool odometryStale() const;
  bool lidarStale() const;
  bool cameraStale() const;

 private:
  bool stale(const agent::StreamStats& s, double limit_s) const;
  HardwareParts parts_;
  const agent::Clock& clock_;
  StaleLimits limits_;
};

}  // namespace clickgo::hardware
