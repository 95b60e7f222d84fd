#pragma once
/// @file camera_rig.hpp
/// @brief Kinematic chain + optical axes + camera: where the camera is for given joints.

#include <array>
#include <string>

#include "clickgo/core/camera_model.hpp"
#include "clickgo/core/kinematics.hpp"

namespace clickgo::core {

/// @brief The optical frame's x, y, z axes written in the last link's frame as signed axes,
/// e.g. {"-z", "-x", "+y"} (paper eq. 10). Must form a right-handed frame.
using OpticalAxes = std::array<std::string, 3>;

/// @brief Rotation last_link_R_optical for the signed axes; throws std::invalid_argument if
/// an entry is not one of +x -x +y -y +z -z (a bare x counts as +x) or the frame is not
/// right-handed.
Eigen::Matrix3d opticalRotation(const OpticalAxes& axes);

/// @brief The camera rig of a robot.
class CameraRig {
 public:
  CameraRig() = default;
  CameraRig(KinematicChain chain, const OpticalAxes& axes, CameraModel camera);

  const KinematicChain& chain() const { return chain_; }
  const CameraModel& camera() const { return camera_; }
  const OpticalAxes& axes() const { return axes_; }
  /// @brief base_T_optical: maps points in the optical frame to the robot base frame.
  Eigen::Isometry3d baseToOptical(const JointValues& joints_deg) const;

 private:
  KinematicChain chain_;
  OpticalAxes axes_{"+x", "+y", "+z"};
  Eigen::Matrix3d link_R_optical_ = Eigen::Matrix3d::Identity();
  CameraModel camera_;
};

}  // namespace clickgo::core
