#pragma once
/// @file simulator.hpp
/// @brief The built-in simulator (SPEC §2): differential drive, lidar, camera, movers.

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "clickgo/agent/clock.hpp"
#include "clickgo/agent/robot_driver.hpp"
#include "clickgo/core/robot_config.hpp"
#include "clickgo/sim/world.hpp"

namespace clickgo::sim {

enum class NoiseKind { ideal, realistic };
/// Parses "ideal" / "realistic"; throws std::invalid_argument otherwise.
NoiseKind parseNoiseKind(const std::string& name);

/// The noise of one trial, drawn once from the seed (SPEC §2 "realistic").
struct NoiseDraw {
  double click_sigma_px = 0.0;
  double fx_scale = 1.0, fy_scale = 1.0;
  double cx_offset_px = 0.0, cy_offset_px = 0.0;
  double k1_offset = 0.0;
  core::JointValues joint_offsets_deg;
  double odom_scale_error = 0.0;  ///< distance scale - 1
  double odom_heading_drift_rad_per_m = 0.0;
  double lidar_sigma_m = 0.0;
};
NoiseDraw drawNoise(NoiseKind kind, const core::RobotConfig& robot, std::mt19937_64& rng);

struct SimOptions {
  NoiseKind noise = NoiseKind::ideal;
  std::uint64_t seed = 1;
  double physics_dt_s = 0.005;
  double lidar_rate_hz = 10.0;
  double camera_rate_hz = 30.0;
  bool render_camera = true;  ///< the bench may switch rendering off
};

class Simulator final : public agent::RobotDriver {
 public:
  /// @param configured the robot file as the agent knows it; the true robot differs from it
  ///        by the noise draw (camera intrinsics, joints, odometry).
  Simulator(World world, core::RobotConfig configured, SimOptions options);
  ~Simulator() override;

  /// Advances the simulation by dt_s (in physics_dt_s sub-steps) and its clock with it.
  void step(double dt_s);
  const agent::Clock& clock() const;
  double time_s() const;

  // RobotDriver
  void commandVelocity(double v_mps, double w_radps) override;
  void commandJoints(const core::JointValues& joints_deg) override;
  std::optional<agent::OdometrySample> latestOdometry() override;
  std::optional<agent::LidarScan> takeScan() override;
  std::optional<agent::CameraFrame> takeFrame() override;
  core::JointValues joints() const override;

  // Ground truth (for the bench, tests and sim_truth logs)
  const World& world() const;
  core::Pose2D truePose() const;
  bool collided() const;
  double pathLength_m() const;
  const NoiseDraw& noise() const;
  /// The true camera rig (perturbed intrinsics) and true joints (with offsets).
  core::CameraRig trueRig() const;
  core::JointValues trueJoints() const;
  /// Where a world floor point appears in the true camera now (OpenCV projection);
  /// nullopt if behind the camera or outside the image.
  std::optional<core::Pixel> truePixelOf(const Eigen::Vector2d& world_point_m) const;
  /// Renders a frame now (independent of the camera rate).
  cv::Mat renderNow() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clickgo::sim
