// An independent pixel -> floor path written separately with OpenCV (cv::undistortPoints with
// tight criteria, cv::Rodrigues rotations, cv::Matx transforms) must agree with the core
// within 1 mm on the floor for random pixels on the strongly distorted presets.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <random>

#include "clickgo/core/projection.hpp"
#include "clickgo/core/robot_config.hpp"
#include "test_support.hpp"

namespace clickgo::test {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

cv::Matx44d homogeneous(const cv::Matx33d& r, const cv::Vec3d& t) {
  return cv::Matx44d(r(0, 0), r(0, 1), r(0, 2), t[0], r(1, 0), r(1, 1), r(1, 2), t[1], r(2, 0),
                     r(2, 1), r(2, 2), t[2], 0, 0, 0, 1);
}

cv::Matx33d rodrigues(const cv::Vec3d& axis_angle) {
  cv::Matx33d r;
  cv::Rodrigues(axis_angle, r);
  return r;
}

/// base_T_optical built without the core: DH rows as Rz Tz Tx Rx, then the signed axes.
cv::Matx44d independentPose(const core::RobotConfig& cfg, const core::JointValues& joints) {
  cv::Matx44d t = cv::Matx44d::eye();
  for (const auto& row : cfg.chain) {
    const double q = row.joint ? joints.at(*row.joint) : 0.0;
    const cv::Matx44d rz = homogeneous(rodrigues({0, 0, (row.theta_deg + q) * kDeg}), {0, 0, 0});
    const cv::Matx44d tz = homogeneous(cv::Matx33d::eye(), {0, 0, row.d_m});
    const cv::Matx44d tx = homogeneous(cv::Matx33d::eye(), {row.a_m, 0, 0});
    const cv::Matx44d rx = homogeneous(rodrigues({row.alpha_deg * kDeg, 0, 0}), {0, 0, 0});
    t = t * rz * tz * tx * rx;
  }
  cv::Matx33d axes;
  for (int c = 0; c < 3; ++c) {
    const std::string& s = cfg.optical_axes[static_cast<size_t>(c)];
    const double sign = s[0] == '-' ? -1.0 : 1.0;
    const char name = s.back();
    for (int r = 0; r < 3; ++r) {
      axes(r, c) = (name - 'x' == r) ? sign : 0.0;
    }
  }
  return t * homogeneous(axes, {0, 0, 0});
}

class Independent : public ::testing::TestWithParam<std::string> {};

TEST_P(Independent, FloorPointsAgreeWithinOneMillimetre) {
  const core::RobotConfig cfg = core::loadRobotConfig(robotFile(GetParam()));
  std::mt19937 rng(2024);
  for (int pose = 0; pose < 3; ++pose) {
    core::JointValues joints = cfg.joints_deg;
    if (pose > 0) {
      for (auto& [name, q] : joints) {
        const auto lim = cfg.joint_limits_deg.at(name);
        std::uniform_real_distribution<double> d(std::max(lim.first, q - 10.0),
                                                 std::min(lim.second, q + 10.0));
        q = d(rng);
      }
    }
    const core::Projector pr(core::CameraModel(cfg.camera), cfg.rig().baseToOptical(joints),
                             cfg.max_range_m);
    const cv::Matx44d t = independentPose(cfg, joints);
    std::uniform_real_distribution<double> u_d(0.0, cfg.camera.width_px);
    std::uniform_real_distribution<double> v_d(0.0, cfg.camera.height_px);
    int compared = 0;
    double max_diff = 0.0;
    for (int i = 0; i < 2000; ++i) {
      const double u = u_d(rng);
      const double v = v_d(rng);
      const cv::Point2d n = cvUndistortNormalized(cfg.camera, u, v);
      const cv::Point2d back = cvProjectNormalized(cfg.camera, n.x, n.y);
      if (std::hypot(back.x - u, back.y - v) > 1e-3) {
        continue;  // OpenCV's own iteration did not converge here
      }
      const cv::Vec4d dir = t * cv::Vec4d(n.x, n.y, 1.0, 0.0);
      const cv::Vec4d origin = t * cv::Vec4d(0, 0, 0, 1);
      const core::FloorHit ours = pr.pixelToFloor({u, v});
      if (dir[2] >= -1e-9) {
        EXPECT_EQ(ours.refusal, core::Refusal::above_horizon);
        continue;
      }
      const double s = -origin[2] / dir[2];
      const double x = origin[0] + s * dir[0];
      const double y = origin[1] + s * dir[1];
      const double range = std::hypot(x, y);
      if (range > cfg.max_range_m + 1e-3) {
        EXPECT_EQ(ours.refusal, core::Refusal::beyond_range);
        continue;
      }
      if (range > cfg.max_range_m - 1e-3) {
        continue;  // too close to the limit to call
      }
      ASSERT_TRUE(ours.ok()) << core::refusalCode(ours.refusal) << " at " << u << "," << v;
      max_diff = std::max(max_diff, std::hypot(ours.point_m.x() - x, ours.point_m.y() - y));
      ++compared;
    }
    EXPECT_GT(compared, 200) << GetParam();
    EXPECT_LT(max_diff, 1e-3) << GetParam() << " pose " << pose;
  }
}

INSTANTIATE_TEST_SUITE_P(Presets, Independent,
                         ::testing::Values("webot.yaml", "rover.yaml", "sidecam.yaml",
                                           "telecam.yaml"),
                         [](const auto& test_param) {
                           return test_param.param.substr(0, test_param.param.find('.'));
                         });

}  // namespace
}  // namespace clickgo::test
