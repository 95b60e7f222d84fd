// The robot presets in resources/robots: the Webot looks forward and 15-25 deg down with
// image up = world up; every preset loads and sees the floor.
#include <gtest/gtest.h>

#include <cmath>

#include "clickgo/core/projection.hpp"
#include "clickgo/core/robot_config.hpp"
#include "test_support.hpp"

namespace clickgo::test {
namespace {

TEST(WebotPreset, LooksForwardAndDownWithImageUpWorldUp) {
  const core::RobotConfig cfg = core::loadRobotConfig(robotFile("webot.yaml"));
  EXPECT_EQ(cfg.name, "webot");
  EXPECT_EQ(cfg.camera.width_px, 640);
  EXPECT_EQ(cfg.camera.height_px, 480);
  EXPECT_LT(std::abs(cfg.camera.distortion[0]), 0.2);  // mild, realistic
  EXPECT_NE(cfg.camera.distortion[0], 0.0);
  EXPECT_EQ(cfg.optical_axes, (core::OpticalAxes{"-z", "-x", "+y"}));
  const Eigen::Isometry3d t = cfg.rig().baseToOptical(cfg.joints_deg);
  const Eigen::Vector3d forward = t.linear().col(2);
  const Eigen::Vector3d right = t.linear().col(0);
  const Eigen::Vector3d image_up = -t.linear().col(1);
  const double down_deg = core::radToDeg(std::asin(-forward.z()));
  EXPECT_GE(down_deg, 15.0);
  EXPECT_LE(down_deg, 25.0);
  EXPECT_GT(forward.x(), 0.9);  // forward, not sideways
  EXPECT_NEAR(forward.y(), 0.0, 1e-9);
  EXPECT_NEAR(right.z(), 0.0, 1e-9);    // no roll: the image's x axis is level
  EXPECT_LT(right.y(), -0.999);         // image right is the robot's right
  EXPECT_GT(image_up.z(), 0.9);         // image up is world up
  EXPECT_GT(t.translation().z(), 0.8);  // a head-height camera
  // The image centre lands on the floor straight ahead.
  const core::Projector pr(core::CameraModel(cfg.camera), t, cfg.max_range_m);
  const core::FloorHit centre = pr.pixelToFloor({cfg.camera.cx, cfg.camera.cy + 40});
  ASSERT_TRUE(centre.ok());
  EXPECT_GT(centre.point_m.x(), 1.0);
  EXPECT_NEAR(centre.point_m.y(), 0.0, 0.02);
}

class EveryPreset : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryPreset, LoadsAndSeesTheFloor) {
  const core::RobotConfig cfg = core::loadRobotConfig(robotFile(GetParam()));
  EXPECT_FALSE(cfg.name.empty());
  EXPECT_GE(cfg.footprint_m.size(), 3u);
  const core::Projector pr(core::CameraModel(cfg.camera), cfg.rig().baseToOptical(cfg.joints_deg),
                           cfg.max_range_m);
  // The bottom-centre pixel sees the floor in front of the robot within range.
  const core::FloorHit hit =
      pr.pixelToFloor({cfg.camera.width_px / 2.0, cfg.camera.height_px - 1.0});
  EXPECT_TRUE(hit.ok() || GetParam() == "sidecam.yaml") << core::refusalCode(hit.refusal);
  int on_floor = 0;
  for (int v = 0; v < cfg.camera.height_px; v += 20) {
    for (int u = 0; u < cfg.camera.width_px; u += 20) {
      on_floor += pr.pixelToFloor({double(u), double(v)}).ok() ? 1 : 0;
    }
  }
  EXPECT_GT(on_floor, 100);
  for (const auto& [name, q] : cfg.joints_deg) {
    EXPECT_GE(q, cfg.joint_limits_deg.at(name).first);
    EXPECT_LE(q, cfg.joint_limits_deg.at(name).second);
  }
}

INSTANTIATE_TEST_SUITE_P(Presets, EveryPreset,
                         ::testing::Values("webot.yaml", "rover.yaml", "sidecam.yaml",
                                           "telecam.yaml"),
                         [](const auto& test_param) {
                           return test_param.param.substr(0, test_param.param.find('.'));
                         });

TEST(ExtraPresets, CoverOtherChainsAxesAndStrongDistortion) {
  const core::RobotConfig rover = core::loadRobotConfig(robotFile("rover.yaml"));
  const core::RobotConfig side = core::loadRobotConfig(robotFile("sidecam.yaml"));
  const core::RobotConfig tele = core::loadRobotConfig(robotFile("telecam.yaml"));
  EXPECT_LE(rover.camera.distortion[0], -0.3);
  EXPECT_LE(side.camera.distortion[0], -0.3);
  EXPECT_GE(tele.camera.distortion[0], 0.35);
  EXPECT_EQ(rover.camera.width_px, 1280);
  EXPECT_EQ(rover.camera.height_px, 720);
  EXPECT_NE(rover.optical_axes, side.optical_axes);
  EXPECT_NE(side.optical_axes, tele.optical_axes);
  EXPECT_EQ(tele.chain.size(), 4u);
  // The sidecam is rolled: the image's x axis points down in the world.
  const Eigen::Isometry3d t = side.rig().baseToOptical(side.joints_deg);
  EXPECT_LT(t.linear().col(0).z(), -0.8);
}

}  // namespace
}  // namespace clickgo::test
