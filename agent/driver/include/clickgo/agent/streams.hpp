#pragma once
/// @file streams.hpp
/// @brief The parts a real robot is made of, each from its own source (hardware file): a
/// base (velocity in, odometry out), a lidar, a camera and the camera joints. A
/// HardwareDriver puts four of them together as one RobotDriver.
///
/// Threads: a source may receive on its own thread (DDS listener, serial reader, capture
/// thread); every method here is thread-safe and never blocks for long. Stamps are on the
/// system clock (seconds since the Unix epoch: ROS 2 header stamps, capture times), which is
/// the agent's clock on a real robot.

#include <cstdint>
#include <optional>
#include <string>

#include "clickgo/agent/robot_driver.hpp"

namespace clickgo::agent {

/// @brief What arrived from a stream so far (for the start-up report and staleness).
struct StreamStats {
  std::uint64_t samples = 0;
  double rate_hz = 0.0;                ///< over the last second or so; 0 before two samples
  std::optional<double> last_local_s;  ///< system-clock seconds when the last one arrived
  int width_px = 0;                    ///< cameras: size of the last frame
  int height_px = 0;
};

class BaseDriver {
 public:
  virtual ~BaseDriver() = default;
  /// @brief Sends a velocity command (an explicit zero too: a base need not time out).
  virtual void commandVelocity(double v_mps, double w_radps) = 0;
  virtual std::optional<OdometrySample> latestOdometry() = 0;
  virtual StreamStats odometryStats() const = 0;
};

class LidarSource {
 public:
  virtual ~LidarSource() = default;
  /// @brief The newest scan not yet taken; sensor_pose from the robot file's lidar.pose.
  virtual std::optional<LidarScan> takeScan() = 0;
  virtual StreamStats stats() const = 0;
};

class CameraSource {
 public:
  virtual ~CameraSource() = default;
  /// @brief The newest frame not yet taken (joints_deg left empty: the HardwareDriver fills
  /// them from the joints at the capture stamp).
  virtual std::optional<CameraFrame> takeFrame() = 0;
  virtual StreamStats stats() const = 0;
};

class JointsDriver {
 public:
  virtual ~JointsDriver() = default;
  virtual void commandJoints(const core::JointValues& joints_deg) = 0;
  virtual core::JointValues joints() const = 0;
};

}  // namespace clickgo::agent
