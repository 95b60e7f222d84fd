#pragma once
/// @file simulator.hpp
/// @brief The built-in simulator (docs/CONTRACT.md §Simulator and noise profiles):
/// differential drive, lidar, camera, movers.
///
/// Behaviour worth knowing (the details live in agent/sim/README.md):
/// - Base: the command is clamped to the TRUE robot's max_speed_mps / max_turn_rate_dps and
///   reached at max_accel_mps2 (linear) and max_accel_mps2 / 0.25 m (angular, rad/s^2);
///   integrated as exact arcs per physics sub-step. The last command is held forever (the
///   agent's safety layer is the watchdog); a non-finite command counts as a stop.
/// - Odometry: its frame is the start pose (it starts at 0, 0, 0). Each increment is the
///   true one with distance x (1 + odom_scale_error) and heading + drift x |distance|.
/// - Lidar: one instantaneous revolution every 1 / lidar_rate_hz, beam i at
///   -pi + i 2 pi / beams in the sensor frame; sees obstacles at least as tall as the lidar's
///   z_m, movers and the bounds; NaN = no return within range_max_m.
/// - Camera: frame k is captured at k / camera_rate_hz (the pose, time and joints are
///   recorded then) and rendered when taken. joints_deg = the commanded joints (what the
///   agent believes); the image uses the true joints and the true intrinsics.
/// - Collision: the footprint against obstacles of any height, movers and the bounds is
///   checked every sub-step; a sub-step that would collide is not taken (the robot stops
///   where it was) and collided() latches. Moving away afterwards is allowed.
/// - Contacts are told apart (ContactKind): the robot's own sub-step into something is
///   robot_moving; a mover stepping into the robot is robot_moving when the robot's true
///   speed is above kStillSpeed_mps or it closes the gap to the mover faster than
///   kApproachSpeed_mps, and robot_still otherwise (a person walked into a robot at rest).
/// - Movers walk back and forth along their paths (standing pause_s at each end). One that
///   does not yield walks on until it touches the robot (a robot_still contact if the robot
///   is at rest) and stops there; one that yields slows down when the robot is within
///   kYieldSlow_m ahead of it in its walking direction (a corridor its width plus
///   kYieldLateral_m each side), stops kYieldStop_m short of it, never comes within 5 cm of
///   it, and walks on when the way is clear. Either kind turns back after waiting 2 s.
/// - All methods are thread-safe; step() is meant to be called from one thread.

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "clickgo/agent/clock.hpp"
#include "clickgo/agent/robot_driver.hpp"
#include "clickgo/agent/simulation.hpp"
#include "clickgo/core/robot_config.hpp"
#include "clickgo/sim/world.hpp"

namespace clickgo::sim {

/// @brief The noise profiles of docs/CONTRACT.md §Simulator and noise profiles.
enum class NoiseKind { ideal, realistic };
/// Parses "ideal" / "realistic"; throws std::invalid_argument otherwise.
NoiseKind parseNoiseKind(const std::string& name);

/// The noise of one trial, drawn once from the seed (the "realistic" profile of
/// docs/CONTRACT.md §Simulator and noise profiles).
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
/// @brief Draws a trial's noise (all zero for ideal; every chain joint gets an offset entry).
NoiseDraw drawNoise(NoiseKind kind, const core::RobotConfig& robot, std::mt19937_64& rng);

/// @brief Simulation options. The seed draws the NoiseDraw and the lidar noise stream.
struct SimOptions {
  NoiseKind noise = NoiseKind::ideal;
  std::uint64_t seed = 1;
  double physics_dt_s = 0.005;
  double lidar_rate_hz = 10.0;
  double camera_rate_hz = 30.0;
  bool render_camera = true;  ///< false: frames still come (ids, stamps, joints), bgr empty
};

/// Above this true speed the robot counts as moving at a contact.
constexpr double kStillSpeed_mps = 0.05;
/// Closing the gap to a mover faster than this counts as moving toward it.
constexpr double kApproachSpeed_mps = 0.01;
/// A yielding mover slows when the robot is this close ahead of it...
constexpr double kYieldSlow_m = 1.5;
/// ... and stops this far short of it.
constexpr double kYieldStop_m = 0.4;
/// Half-width of the corridor ahead of a yielding mover beyond its radius.
constexpr double kYieldLateral_m = 0.2;

/// @brief Who made a contact: the robot moving into something, or a mover walking into a
/// robot standing still.
enum class ContactKind { robot_moving, robot_still };
/// "robot_moving" / "robot_still".
const char* contactKindName(ContactKind kind);

/// @brief A contact (ground truth, for reports).
struct CollisionEvent {
  double t_s = 0.0;                   ///< sim time
  core::Pose2D pose;                  ///< true pose where the robot stopped
  double v_mps = 0.0, w_radps = 0.0;  ///< true speeds it hit with
  std::string what;                   ///< "bounds", "obstacle <i>" (world order) or "mover <i>"
  ContactKind kind = ContactKind::robot_moving;
  double approach_mps = 0.0;  ///< how fast the robot closed the gap (mover contacts)
};

/// @brief The simulated robot in its world; a RobotDriver driven by step().
class Simulator final : public agent::RobotDriver, public agent::SimulationControl {
 public:
  /// @brief Throws core::ConfigError (key "start") if the robot starts in collision.
  /// @param configured the robot file as the agent knows it; the true robot differs from it
  ///        by the noise draw (camera intrinsics, joints, odometry).
  Simulator(World world, core::RobotConfig configured, SimOptions options);
  ~Simulator() override;

  /// @brief Advances the simulation by dt_s (in physics_dt_s sub-steps, split exactly at the
  /// sensor sample times) and its clock with it. dt_s <= 0 or non-finite does nothing.
  void step(double dt_s) override;
  /// @brief The simulation clock (a ManualClock starting at 0, advanced by step()).
  const agent::Clock& clock() const override;
  /// @brief clock().now_s().
  double time_s() const override;

  // RobotDriver
  void commandVelocity(double v_mps, double w_radps) override;
  void commandJoints(const core::JointValues& joints_deg) override;
  std::optional<agent::OdometrySample> latestOdometry() override;
  std::optional<agent::LidarScan> takeScan() override;
  std::optional<agent::CameraFrame> takeFrame() override;
  core::JointValues joints() const override;

  // Ground truth (for the bench, tests and sim_truth logs)
  /// @brief The world as loaded.
  const World& world() const;
  /// @brief The true pose in the world frame.
  core::Pose2D truePose() const override;
  /// @brief True once the footprint has touched anything (latched).
  bool collided() const override;
  /// @brief The first collision, if any (what, when, where, how fast).
  std::optional<CollisionEvent> firstCollision() const;
  /// @brief The first contact of that kind, if any.
  std::optional<CollisionEvent> firstContact(ContactKind kind) const;
  /// @brief True distance driven (sum of |ds|), metres.
  double pathLength_m() const;
  /// @brief Where each mover is now (world order).
  std::vector<Eigen::Vector2d> moverPositions() const;
  /// @brief This trial's noise draw.
  const NoiseDraw& noise() const;
  /// The true camera rig (perturbed intrinsics) and true joints (with offsets).
  core::CameraRig trueRig() const;
  core::JointValues trueJoints() const;
  /// @brief Where a world floor point appears in the true camera now (cv::projectPoints);
  /// nullopt if behind the camera, outside the field of view or outside [0, w-1] x [0, h-1].
  /// Occlusion is not considered (a point behind a wall still has a pixel).
  std::optional<core::Pixel> truePixelOf(const Eigen::Vector2d& world_point_m) const override;
  /// @brief Renders a frame now (independent of the camera rate), even with render_camera off.
  cv::Mat renderNow() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clickgo::sim
