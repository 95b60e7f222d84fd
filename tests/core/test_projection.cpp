// Pixel -> floor -> pixel round trips on every preset, and every refusal code.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "clickgo/core/projection.hpp"
#include "clickgo/core/robot_config.hpp"
#include "test_support.hpp"

namespace clickgo::test {
namespace {

using core::Pixel;
using core::Projector;
using core::Refusal;

Projector projectorFor(const core::RobotConfig& cfg, const core::JointValues& joints) {
  return Projector(core::CameraModel(cfg.camera), cfg.rig().baseToOptical(joints), cfg.max_range_m);
}

class PresetRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(PresetRoundTrip, PixelFloorPixelBelowMilliPixel) {
  const core::RobotConfig cfg = core::loadRobotConfig(robotFile(GetParam()));
  std::vector<core::JointValues> poses{cfg.joints_deg};
  // Also the joints at both limits (clamped into range).
  core::JointValues lo;
  core::JointValues hi;
  for (const auto& [name, lim] : cfg.joint_limits_deg) {
    lo[name] = 0.7 * lim.first + 0.3 * cfg.joints_deg.at(name);
    hi[name] = 0.7 * lim.second + 0.3 * cfg.joints_deg.at(name);
  }
  poses.push_back(lo);
  poses.push_back(hi);
  int n_ok = 0;
  double max_err = 0.0;
  for (const auto& joints : poses) {
    const Projector pr = projectorFor(cfg, joints);
    const int w = cfg.camera.width_px;
    const int h = cfg.camera.height_px;
    for (double v = 0.0; v < h; v += h / 40.0) {
      for (double u = 0.0; u < w; u += w / 40.0) {
        const core::FloorHit hit = pr.pixelToFloor({u, v});
        if (hit.refusal == Refusal::above_horizon) {
          continue;
        }
        ASSERT_NE(hit.refusal, Refusal::outside_image) << u << "," << v;
        // beyond_range still carries the floor point; it must round-trip too.
        // At the very border the re-projection may land a hair outside (then outside_image
        // is right); the pixel is still computed and must match.
        const core::PixelHit back = pr.floorToPixel(hit.point_m);
        ASSERT_NE(back.refusal, Refusal::behind_camera) << GetParam() << " " << u << "," << v;
        max_err = std::max(max_err, std::hypot(back.pixel.u - u, back.pixel.v - v));
        ++n_ok;
      }
    }
  }
  EXPECT_GT(n_ok, 500);
  EXPECT_LT(max_err, 1e-3) << GetParam();
}

TEST_P(PresetRoundTrip, FloorPixelFloorBelowTenthOfMillimetre) {
  const core::RobotConfig cfg = core::loadRobotConfig(robotFile(GetParam()));
  const Projector pr = projectorFor(cfg, cfg.joints_deg);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> xy(-8.0, 8.0);
  int checked = 0;
  for (int i = 0; i < 20000 && checked < 300; ++i) {
    const Eigen::Vector2d f(xy(rng), xy(rng));
    const core::PixelHit px = pr.floorToPixel(f);
    if (!px.ok()) {
      continue;
    }
    const core::FloorHit back = pr.pixelToFloor(px.pixel);
    if (back.refusal == Refusal::beyond_range || back.ok()) {
      EXPECT_LT((back.point_m - f).norm(), 1e-4);
      ++checked;
    } else {
      ADD_FAILURE() << "refused " << core::refusalCode(back.refusal);
    }
  }
  EXPECT_GT(checked, 100);
}

INSTANTIATE_TEST_SUITE_P(Presets, PresetRoundTrip,
                         ::testing::Values("webot.yaml", "rover.yaml", "sidecam.yaml",
                                           "telecam.yaml"),
                         [](const auto& test_param) {
                           return test_param.param.substr(0, test_param.param.find('.'));
                         });

class Refusals : public ::testing::Test {
 protected:
  core::RobotConfig cfg_ = core::loadRobotConfig(robotFile("webot.yaml"));
  Projector pr_ = projectorFor(cfg_, cfg_.joints_deg);
};

TEST_F(Refusals, OutsideImage) {
  for (const Pixel p : {Pixel{-0.5, 400}, Pixel{640.0, 400}, Pixel{320, 480.0}, Pixel{320, -1},
                        Pixel{std::nan(""), 400}, Pixel{320, INFINITY}}) {
    EXPECT_EQ(pr_.pixelToFloor(p).refusal, Refusal::outside_image) << p.u << "," << p.v;
  }
  EXPECT_TRUE(pr_.pixelToFloor({639.99, 479.99}).ok());
  EXPECT_TRUE(pr_.pixelToFloor({0.0, 479.99}).ok());
}

TEST_F(Refusals, AboveHorizon) {
  // 20 deg down with a vertical half-field of about 24 deg: the top rows see the sky.
  EXPECT_EQ(pr_.pixelToFloor({320, 0}).refusal, Refusal::above_horizon);
  // Looking up: nothing hits the floor.
  const Projector up = projectorFor(cfg_, {{"pan", 0.0}, {"tilt", -10.0}});
  EXPECT_EQ(up.pixelToFloor({320, 100}).refusal, Refusal::above_horizon);
  // A camera below the floor (its rays hit z = 0 behind it) also refuses.
  Eigen::Isometry3d under = pr_.baseToOptical();
  under.translation().z() = -0.5;
  const Projector below(pr_.camera(), under, 6.0);
  EXPECT_EQ(below.pixelToFloor({320, 400}).refusal, Refusal::above_horizon);
}

TEST_F(Refusals, BeyondRangeKeepsThePoint) {
  const Projector near(pr_.camera(), pr_.baseToOptical(), 2.0);
  const core::FloorHit far = near.pixelToFloor({320, 300});  // about 2.6 m away
  EXPECT_EQ(far.refusal, Refusal::beyond_range);
  EXPECT_GT(far.point_m.norm(), 2.0);
  const core::FloorHit ok = pr_.pixelToFloor({320, 300});
  EXPECT_TRUE(ok.ok());
  EXPECT_NEAR((ok.point_m - far.point_m).norm(), 0.0, 1e-12);
}

TEST_F(Refusals, FloorToPixelBehindCameraAndOutsideImage) {
  EXPECT_EQ(pr_.floorToPixel({-2.0, 0.0}).refusal, Refusal::behind_camera);
  EXPECT_EQ(pr_.floorToPixel({0.05, 0.0}).refusal, Refusal::outside_image);  // under the lens
  EXPECT_EQ(pr_.floorToPixel({2.0, 5.0}).refusal, Refusal::outside_image);   // far left
  const core::PixelHit ok = pr_.floorToPixel({2.0, 0.0});
  ASSERT_TRUE(ok.ok());
  EXPECT_NEAR(ok.pixel.u, cfg_.camera.cx, 2.0);
}

TEST(RefusalCodes, RoundTripAndPlainMessages) {
  const std::vector<std::pair<Refusal, std::string>> codes{
      {Refusal::none, "ok"},
      {Refusal::outside_image, "outside_image"},
      {Refusal::above_horizon, "above_horizon"},
      {Refusal::beyond_range, "beyond_range"},
      {Refusal::behind_camera, "behind_camera"},
      {Refusal::on_obstacle, "on_obstacle"},
      {Refusal::stale_frame, "stale_frame"},
      {Refusal::unreachable, "unreachable"}};
  std::set<std::string> messages;
  for (const auto& [r, code] : codes) {
    EXPECT_EQ(core::refusalCode(r), code);
    ASSERT_TRUE(core::refusalFromCode(code).has_value());
    EXPECT_EQ(*core::refusalFromCode(code), r);
    messages.insert(std::string(core::refusalMessage(r)));
  }
  EXPECT_EQ(messages.size(), codes.size());
  EXPECT_FALSE(core::refusalFromCode("no_such_code").has_value());
  EXPECT_NE(core::refusalMessage(Refusal::above_horizon).find("above the horizon"),
            std::string::npos);
  EXPECT_EQ(core::refusalMessage(Refusal::beyond_range, 6.0),
            "Too far: clicks must be within 6.0 m of the robot");
  EXPECT_EQ(core::refusalMessage(Refusal::on_obstacle, 6.0),
            std::string(core::refusalMessage(Refusal::on_obstacle)));
}

}  // namespace
}  // namespace clickgo::test
