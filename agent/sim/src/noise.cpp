/// @file noise.cpp
/// @brief The noise profiles of docs/CONTRACT.md §Simulator and noise profiles, drawn once per
/// trial from the seed.

#include <stdexcept>

#include "clickgo/core/kinematics.hpp"
#include "clickgo/sim/simulator.hpp"

namespace clickgo::sim {

NoiseKind parseNoiseKind(const std::string& name) {
  if (name == "ideal") {
    return NoiseKind::ideal;
  }
  if (name == "realistic") {
    return NoiseKind::realistic;
  }
  throw std::invalid_argument("unknown noise profile '" + name + "' (ideal or realistic)");
}

NoiseDraw drawNoise(NoiseKind kind, const core::RobotConfig& robot, std::mt19937_64& rng) {
  NoiseDraw d;
  // Joint names in chain order; every joint gets an entry (0 when ideal).
  const std::vector<std::string> joints = core::KinematicChain(robot.chain).jointNames();
  for (const auto& name : joints) {
    d.joint_offsets_deg[name] = 0.0;
  }
  if (kind == NoiseKind::ideal) {
    return d;
  }
  // The order of the draws is part of the contract "a seed reproduces a run": keep it.
  std::normal_distribution<double> n01(0.0, 1.0);
  d.click_sigma_px = 1.5;
  d.fx_scale = 1.0 + 0.005 * n01(rng);
  d.fy_scale = 1.0 + 0.005 * n01(rng);
  d.cx_offset_px = 1.5 * n01(rng);
  d.cy_offset_px = 1.5 * n01(rng);
  d.k1_offset = 0.01 * n01(rng);
  for (const auto& name : joints) {
    d.joint_offsets_deg[name] = 0.3 * n01(rng);
  }
  d.odom_scale_error = 0.01 * n01(rng);
  d.odom_heading_drift_rad_per_m = core::degToRad(1.0) * n01(rng);
  d.lidar_sigma_m = 0.01;
  return d;
}

}  // namespace clickgo::sim
