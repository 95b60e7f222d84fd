// The DH chain and the optical axes against rotations and translations written out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "clickgo/core/camera_rig.hpp"
#include "clickgo/core/kinematics.hpp"

namespace clickgo::test {
namespace {

using core::degToRad;
using core::DhRow;

Eigen::Matrix4d rotZ(double deg) {
  const double c = std::cos(degToRad(deg));
  const double s = std::sin(degToRad(deg));
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 0) = c;
  m(0, 1) = -s;
  m(1, 0) = s;
  m(1, 1) = c;
  return m;
}

Eigen::Matrix4d rotX(double deg) {
  const double c = std::cos(degToRad(deg));
  const double s = std::sin(degToRad(deg));
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(1, 1) = c;
  m(1, 2) = -s;
  m(2, 1) = s;
  m(2, 2) = c;
  return m;
}

Eigen::Matrix4d trans(double x, double y, double z) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 3) = x;
  m(1, 3) = y;
  m(2, 3) = z;
  return m;
}

TEST(Dh, RowIsRzTzTxRx) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ang(-180.0, 180.0);
  std::uniform_real_distribution<double> len(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    DhRow row;
    row.joint = "j";
    row.theta_deg = ang(rng);
    row.d_m = len(rng);
    row.a_m = len(rng);
    row.alpha_deg = ang(rng);
    const double q = ang(rng);
    const Eigen::Matrix4d expected =
        rotZ(row.theta_deg + q) * trans(0, 0, row.d_m) * trans(row.a_m, 0, 0) * rotX(row.alpha_deg);
    EXPECT_TRUE(core::dhTransform(row, q).matrix().isApprox(expected, 1e-12));
  }
}

TEST(Dh, FixedRowIgnoresTheJointValue) {
  DhRow row{std::nullopt, 30.0, 0.5, 0.1, -90.0};
  EXPECT_TRUE(core::dhTransform(row, 45.0).matrix().isApprox(core::dhTransform(row, 0.0).matrix()));
}

TEST(Dh, StandardMatrixHasNoPaperTypos) {
  // Paper eq. 7 prints a 1 at row 2 column 2 and drops the 1 of row 3; the standard matrix
  // for theta = 90, alpha = 90 is [[0,0,1,0],[1,0,0,a],[0,1,0,d],[0,0,0,1]].
  DhRow row{std::nullopt, 90.0, 0.3, 0.2, 90.0};
  Eigen::Matrix4d expected;
  expected << 0, 0, 1, 0, 1, 0, 0, 0.2, 0, 1, 0, 0.3, 0, 0, 0, 1;
  EXPECT_TRUE(core::dhTransform(row, 0.0).matrix().isApprox(expected, 1e-12));
}

TEST(Chain, ComposesRowsInOrderWithNamedJoints) {
  const std::vector<DhRow> rows{{std::nullopt, 10.0, 0.9, 0.05, 0.0},
                                {std::string("pan"), 0.0, 0.3, 0.0, -90.0},
                                {std::string("tilt"), -90.0, 0.0, 0.04, 0.0}};
  const core::KinematicChain chain(rows);
  EXPECT_EQ(chain.jointNames(), (std::vector<std::string>{"pan", "tilt"}));
  const Eigen::Matrix4d expected = rotZ(10) * trans(0.05, 0, 0.9) * rotZ(25) * trans(0, 0, 0.3) *
                                   rotX(-90) * rotZ(-90 + 15) * trans(0.04, 0, 0);
  EXPECT_TRUE(chain.transform({{"pan", 25.0}, {"tilt", 15.0}}).matrix().isApprox(expected, 1e-12));
  // Missing joints count as 0 deg.
  const Eigen::Matrix4d at_zero =
      rotZ(10) * trans(0.05, 0, 0.9) * trans(0, 0, 0.3) * rotX(-90) * rotZ(-90) * trans(0.04, 0, 0);
  EXPECT_TRUE(chain.transform({}).matrix().isApprox(at_zero, 1e-12));
}

TEST(Chain, WebotLikeHeadWrittenOutByHand) {
  // The example chain of docs/CONTRACT.md §Robot file at pan = 0, tilt = 20: the last link's
  // x axis is (sin 20, 0, cos 20), y is (cos 20, 0, -sin 20), z is +y of the base; the origin
  // is (0.05 + 0.04 sin 20, 0, 0.9 + 0.3 + 0.04 cos 20).
  const core::KinematicChain chain({{std::nullopt, 0.0, 0.90, 0.05, 0.0},
                                    {std::string("pan"), 0.0, 0.30, 0.0, -90.0},
                                    {std::string("tilt"), -90.0, 0.0, 0.04, 0.0}});
  const Eigen::Isometry3d t = chain.transform({{"pan", 0.0}, {"tilt", 20.0}});
  const double s = std::sin(degToRad(20.0));
  const double c = std::cos(degToRad(20.0));
  EXPECT_TRUE(t.linear().col(0).isApprox(Eigen::Vector3d(s, 0, c), 1e-12));
  EXPECT_TRUE(t.linear().col(1).isApprox(Eigen::Vector3d(c, 0, -s), 1e-12));
  EXPECT_TRUE(t.linear().col(2).isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
  EXPECT_TRUE(t.translation().isApprox(Eigen::Vector3d(0.05 + 0.04 * s, 0, 1.2 + 0.04 * c), 1e-12));
}

TEST(OpticalAxes, PaperEquation10) {
  // optical x = -z_link, optical y = -x_link, optical z = +y_link.
  Eigen::Matrix3d expected;
  expected << 0, -1, 0, 0, 0, 1, -1, 0, 0;
  EXPECT_TRUE(core::opticalRotation({"-z", "-x", "+y"}).isApprox(expected));
  EXPECT_TRUE(core::opticalRotation({"x", "y", "z"}).isIdentity());
}

TEST(OpticalAxes, RefusesBadAxes) {
  EXPECT_THROW(core::opticalRotation({"-z", "-x", "+w"}), std::invalid_argument);
  EXPECT_THROW(core::opticalRotation({"+x", "+y", "-z"}), std::invalid_argument);  // left-handed
  EXPECT_THROW(core::opticalRotation({"+x", "+x", "+z"}), std::invalid_argument);  // repeated
  EXPECT_THROW(core::opticalRotation({"", "+y", "+z"}), std::invalid_argument);
}

TEST(Rig, BaseToOpticalAppliesTheAxesAfterTheChain) {
  const core::KinematicChain chain({{std::string("tilt"), -90.0, 1.0, 0.0, -90.0}});
  const core::CameraRig rig(chain, {"-z", "-x", "+y"}, core::CameraModel());
  const Eigen::Isometry3d t = rig.baseToOptical({{"tilt", 0.0}});
  // Rz(-90) Tz(1) Rx(-90): last link x = -y_base, y = -z_base... written out:
  const Eigen::Matrix4d link = rotZ(-90) * trans(0, 0, 1) * rotX(-90);
  Eigen::Matrix4d axes = Eigen::Matrix4d::Identity();
  axes.block<3, 3>(0, 0) = core::opticalRotation({"-z", "-x", "+y"});
  EXPECT_TRUE(t.matrix().isApprox(link * axes, 1e-12));
}

}  // namespace
}  // namespace clickgo::test
