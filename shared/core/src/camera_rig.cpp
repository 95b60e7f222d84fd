#include "clickgo/core/camera_rig.hpp"

#include <stdexcept>

namespace clickgo::core {
namespace {

Eigen::Vector3d signedAxis(const std::string& text) {
  std::string s = text;
  double sign = 1.0;
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) {
    sign = s[0] == '-' ? -1.0 : 1.0;
    s = s.substr(1);
  }
  if (s == "x" || s == "X") {
    return sign * Eigen::Vector3d::UnitX();
  }
  if (s == "y" || s == "Y") {
    return sign * Eigen::Vector3d::UnitY();
  }
  if (s == "z" || s == "Z") {
    return sign * Eigen::Vector3d::UnitZ();
  }
  throw std::invalid_argument("optical axis '" + text + "' is not one of +x -x +y -y +z -z");
}

}  // namespace

Eigen::Matrix3d opticalRotation(const OpticalAxes& axes) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i) {
    r.col(i) = signedAxis(axes[static_cast<size_t>(i)]);
  }
  if (!(r.determinant() > 0.5)) {
    throw std::invalid_argument("optical axes [" + axes[0] + ", " + axes[1] + ", " + axes[2] +
                                "] do not form a right-handed frame");
  }
  return r;
}

CameraRig::CameraRig(KinematicChain chain, const OpticalAxes& axes, CameraModel camera)
    : chain_(std::move(chain)),
      axes_(axes),
      link_R_optical_(opticalRotation(axes)),
      camera_(std::move(camera)) {}

Eigen::Isometry3d CameraRig::baseToOptical(const JointValues& joints_deg) const {
  Eigen::Isometry3d link_T_optical = Eigen::Isometry3d::Identity();
  link_T_optical.linear() = link_R_optical_;
  return chain_.transform(joints_deg) * link_T_optical;
}

}  // namespace clickgo::core
