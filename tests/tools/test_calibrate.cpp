// clickgo-calibrate on synthetic pictures of known cameras: the real binary, its camera_info
// read back with the core's loader, compared with the truth.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "board_render.hpp"
#include "calibrate_test_util.hpp"
#include "clickgo/core/projection.hpp"
#include "clickgo/core/robot_config.hpp"

namespace clickgo::test {
namespace {

const tools::BoardSpec kBoard{9, 6, 0.03};
const std::string kBoardArgs = "--board 9x6 --square-m 0.03";

/// Largest distance (px) between a pixel and where the calibrated camera's ray through it
/// lands in the true camera, over a grid of the image (`inner`: the middle 80 % only).
double worstRayErrorPx(const core::CameraIntrinsics& truth, const core::CameraIntrinsics& got,
                       bool inner) {
  const core::CameraModel t(truth);
  const core::CameraModel g(got);
  double worst = 0.0;
  const double w = truth.width_px - 1.0;
  const double h = truth.height_px - 1.0;
  for (int i = 0; i <= 32; ++i) {
    for (int j = 0; j <= 24; ++j) {
      double fu = i / 32.0;
      double fv = j / 24.0;
      if (inner) {
        fu = 0.1 + 0.8 * fu;
        fv = 0.1 + 0.8 * fv;
      }
      const core::Pixel p{fu * w, fv * h};
      const auto ray = g.pixelToNormalized(p);
      if (!ray) {
        return std::numeric_limits<double>::infinity();
      }
      const core::Pixel q = t.normalizedToPixel(*ray);
      worst = std::max(worst, std::hypot(q.u - p.u, q.v - p.v));
    }
  }
  return worst;
}

/// The preset robot file with camera.calibration pointing at `calibration` (written in dir).
core::RobotConfig robotWithCalibration(const TempDir& dir, const std::string& robot,
                                       const std::string& calibration) {
  const std::string text = readFile(std::string(CLICKGO_ROBOTS_DIR) + "/" + robot);
  const std::string path = dir.file("robot.yaml");
  std::ofstream(path) << std::regex_replace(text, std::regex("calibration: *[^ \\n]+"),
                                            "calibration: " + calibration);
  return core::loadRobotConfig(path);
}

/// Largest floor error (m) of pixel -> floor through the calibrated camera, over floor points
/// 1 to max_x_m ahead and up to 1 m to the side that the true camera sees.
double worstFloorErrorM(const core::RobotConfig& truth, const core::RobotConfig& calibrated,
                        double max_x_m) {
  const core::Projector t(core::CameraModel(truth.camera),
                          truth.rig().baseToOptical(truth.joints_deg), 100.0);
  const core::Projector c(core::CameraModel(calibrated.camera),
                          calibrated.rig().baseToOptical(calibrated.joints_deg), 100.0);
  double worst = 0.0;
  int seen = 0;
  for (double x = 1.0; x <= max_x_m + 1e-9; x += 0.25) {
    for (double y = -1.0; y <= 1.0 + 1e-9; y += 0.25) {
      const core::PixelHit px = t.floorToPixel({x, y});
      if (!px.ok()) {
        continue;
      }
      const core::FloorHit hit = c.pixelToFloor(px.pixel);
      if (!hit.ok()) {
        return std::numeric_limits<double>::infinity();
      }
      ++seen;
      worst = std::max(worst, (hit.point_m - Eigen::Vector2d(x, y)).norm());
    }
  }
  return seen > 0 ? worst : std::numeric_limits<double>::infinity();
}

struct Recovered {
  core::CameraIntrinsics k;
  nlohmann::json summary;
  RunResult run;
};

/// Renders 15 varied views through the preset's camera, runs the binary, reads its file.
Recovered calibratePreset(const TempDir& dir, const std::string& preset, double noise_gray) {
  const core::CameraIntrinsics truth = presetCamera(preset);
  const BoardRenderer renderer(truth);
  const auto images =
      writeViews(dir, renderer, kBoard, renderer.variedPoses(kBoard, 15), noise_gray);
  const std::string yaml = dir.file("camera.yaml");
  const std::string json = dir.file("summary.json");
  Recovered r;
  r.run = runCalibrate(
      dir, kBoardArgs + " --camera-name test_cam --out '" + yaml + "' --json '" + json + "'",
      images);
  if (r.run.code == 0) {
    r.k = core::loadCameraInfo(yaml);
    r.summary = nlohmann::json::parse(readFile(json));
  }
  return r;
}

/// The tolerances of the brief: fx fy cx cy within 0.5 %, k1 within 0.02, RMS < 0.3 px.
void expectCloseToTruth(const std::string& robot, double noise_gray) {
  TempDir dir;
  const core::RobotConfig truth_robot =
      core::loadRobotConfig(std::string(CLICKGO_ROBOTS_DIR) + "/" + robot);
  const core::CameraIntrinsics truth = truth_robot.camera;
  const std::string preset =
      std::filesystem::path(truth_robot.calibration_file).filename().string();
  const Recovered r = calibratePreset(dir, preset, noise_gray);
  ASSERT_EQ(r.run.code, 0) << r.run.err;
  const auto& k = r.k;
  EXPECT_NEAR(k.fx, truth.fx, 0.005 * truth.fx);
  EXPECT_NEAR(k.fy, truth.fy, 0.005 * truth.fy);
  EXPECT_NEAR(k.cx, truth.cx, 0.005 * truth.cx);
  EXPECT_NEAR(k.cy, truth.cy, 0.005 * truth.cy);
  EXPECT_NEAR(k.distortion[0], truth.distortion[0], 0.02);
  const double rms_px = r.summary.at("rms_px").get<double>();
  EXPECT_LT(rms_px, 0.3);
  EXPECT_EQ(r.summary.at("views_used"), 15);
  EXPECT_EQ(k.width_px, truth.width_px);
  EXPECT_EQ(k.height_px, truth.height_px);
  EXPECT_EQ(k.camera_name, "test_cam");
  // The file and the summary say the same.
  EXPECT_NEAR(r.summary.at("fx").get<double>(), k.fx, 1e-6 * k.fx);
  EXPECT_NEAR(r.summary.at("cy").get<double>(), k.cy, 1e-6 * k.cy);
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_NEAR(r.summary.at("distortion").at(i).get<double>(), k.distortion[i], 1e-8);
  }
  const double ray_all_px = worstRayErrorPx(truth, k, false);
  const double ray_inner_px = worstRayErrorPx(truth, k, true);
  EXPECT_LT(ray_inner_px, 1.0);
  // Where the file goes: the robot file's camera.calibration, read by loadRobotConfig.
  const core::RobotConfig calibrated = robotWithCalibration(dir, robot, "camera.yaml");
  EXPECT_EQ(calibrated.camera.fx, k.fx);
  const double floor_3m = worstFloorErrorM(truth_robot, calibrated, 3.0);
  const double floor_5m = worstFloorErrorM(truth_robot, calibrated, 5.0);
  EXPECT_LT(floor_3m, 0.05);
  std::printf(
      "ACCURACY %s noise %.0f: fx %+.3f %% fy %+.3f %% cx %+.2f px cy %+.2f px k1 %+.4f "
      "k2 %+.4f p1 %+.5f p2 %+.5f k3 %+.4f RMS %.3f px; ray error max %.2f px (inner 80 %%: "
      "%.2f px); floor error max %.1f cm to 3 m, %.1f cm to 5 m\n",
      preset.c_str(), noise_gray, 100.0 * (k.fx / truth.fx - 1.0), 100.0 * (k.fy / truth.fy - 1.0),
      k.cx - truth.cx, k.cy - truth.cy, k.distortion[0] - truth.distortion[0],
      k.distortion[1] - truth.distortion[1], k.distortion[2] - truth.distortion[2],
      k.distortion[3] - truth.distortion[3], k.distortion[4] - truth.distortion[4], rms_px,
      ray_all_px, ray_inner_px, 100.0 * floor_3m, 100.0 * floor_5m);
}

TEST(Calibrate, RecoversTheWebotCamera) {
  expectCloseToTruth("webot.yaml", 0.0);
}

TEST(Calibrate, RecoversAStronglyDistortedCamera) {
  expectCloseToTruth("rover.yaml", 0.0);  // k1 = -0.35, 1280x720
}

TEST(Calibrate, RecoversTheWebotCameraWithPixelNoise) {
  expectCloseToTruth("webot.yaml", 2.0);  // Gaussian, sigma 2 gray levels
}

TEST(Calibrate, RecoversTheDistortedCameraWithPixelNoise) {
  expectCloseToTruth("rover.yaml", 2.0);
}

}  // namespace
}  // namespace clickgo::test
