#pragma once
/// @file kinematics.hpp
/// @brief Denavit-Hartenberg chain A = Rz(theta) Tz(d) Tx(a) Rx(alpha) (paper eq. 6-9).

#include <optional>
#include <string>
#include <vector>

#include "clickgo/core/types.hpp"

namespace clickgo::core {

/// @brief One standard DH row. If joint is set, theta = theta_deg + q(joint).
struct DhRow {
  std::optional<std::string> joint;
  double theta_deg = 0.0;
  double d_m = 0.0;
  double a_m = 0.0;
  double alpha_deg = 0.0;
};

/// @brief The standard DH matrix of one row for a given joint value (deg).
Eigen::Isometry3d dhTransform(const DhRow& row, double q_deg);

/// @brief A chain of DH rows from the base frame to the camera's last link.
class KinematicChain {
 public:
  KinematicChain() = default;
  explicit KinematicChain(std::vector<DhRow> rows);

  const std::vector<DhRow>& rows() const { return rows_; }
  /// @brief Names of the joints in chain order.
  std::vector<std::string> jointNames() const;
  /// @brief base_T_last for the given joints (missing joints count as 0 deg).
  Eigen::Isometry3d transform(const JointValues& joints_deg) const;

 private:
  std::vector<DhRow> rows_;
};

}  // namespace clickgo::core
