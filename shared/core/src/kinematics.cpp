#include "clickgo/core/kinematics.hpp"

#include <cmath>

namespace clickgo::core {

Eigen::Isometry3d dhTransform(const DhRow& row, double q_deg) {
  const double theta = degToRad(row.theta_deg + (row.joint ? q_deg : 0.0));
  const double alpha = degToRad(row.alpha_deg);
  const double ct = std::cos(theta);
  const double st = std::sin(theta);
  const double ca = std::cos(alpha);
  const double sa = std::sin(alpha);
  // Standard DH: Rz(theta) Tz(d) Tx(a) Rx(alpha).
  Eigen::Matrix4d m;
  m << ct, -st * ca, st * sa, row.a_m * ct,  //
      st, ct * ca, -ct * sa, row.a_m * st,   //
      0.0, sa, ca, row.d_m,                  //
      0.0, 0.0, 0.0, 1.0;
  Eigen::Isometry3d t;
  t.matrix() = m;
  return t;
}

KinematicChain::KinematicChain(std::vector<DhRow> rows) : rows_(std::move(rows)) {}

std::vector<std::string> KinematicChain::jointNames() const {
  std::vector<std::string> names;
  for (const auto& row : rows_) {
    if (row.joint) {
      names.push_back(*row.joint);
    }
  }
  return names;
}

Eigen::Isometry3d KinematicChain::transform(const JointValues& joints_deg) const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (const auto& row : rows_) {
    double q = 0.0;
    if (row.joint) {
      const auto it = joints_deg.find(*row.joint);
      if (it != joints_deg.end()) {
        q = it->second;
      }
    }
    t = t * dhTransform(row, q);
  }
  return t;
}

}  // namespace clickgo::core
