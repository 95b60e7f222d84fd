// Corner detection on synthetic pictures: the detectors against the true corner pixels.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "board_render.hpp"
#include "calibration.hpp"

namespace clickgo::test {
namespace {

const tools::BoardSpec kBoard{9, 6, 0.03};

const char* detectorName(tools::Detector d) {
  return d == tools::Detector::kClassic       ? "classic"
         : d == tools::Detector::kSectorBased ? "sb"
                                              : "auto";
}

struct CornerStats {
  int found = 0;
  double mean_px = 0.0;
  double max_px = 0.0;
};

/// Distance of each detected corner to the nearest true one (the order a detector reports a
/// board in does not matter here).
void addErrors(const std::vector<cv::Point2f>& corners, const std::vector<cv::Point2f>& truth,
               CornerStats& st, double& sum, int& n) {
  for (const auto& c : corners) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& t : truth) {
      best = std::min(best, static_cast<double>(cv::norm(c - t)));
    }
    sum += best;
    ++n;
    st.max_px = std::max(st.max_px, best);
  }
}

CornerStats measure(const std::string& camera, size_t views, tools::Detector detector,
                    double noise_gray) {
  const BoardRenderer renderer(presetCamera(camera));
  const auto poses = renderer.variedPoses(kBoard, static_cast<int>(views));
  CornerStats st;
  double sum = 0.0;
  int n = 0;
  double total_ms = 0.0;
  for (size_t i = 0; i < poses.size(); ++i) {
    const cv::Mat img = renderer.render(kBoard, poses[i], noise_gray, static_cast<unsigned>(i + 1));
    const auto t0 = std::chrono::steady_clock::now();
    const auto corners = tools::detectBoard(img, kBoard, detector);
    total_ms +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!corners.empty()) {
      ++st.found;
      addErrors(corners, renderer.trueCorners(kBoard, poses[i]), st, sum, n);
    }
  }
  st.mean_px = n > 0 ? sum / n : 0.0;
  std::printf(
      "CORNERS %-18s noise %.0f %-7s found %2d/%zu mean %.3f px max %.3f px %.0f ms/image\n",
      camera.c_str(), noise_gray, detectorName(detector), st.found, views, st.mean_px, st.max_px,
      total_ms / static_cast<double>(views));
  return st;
}

TEST(Detect, ClassicCornersAreSubpixel) {
  for (const double noise : {0.0, 2.0}) {
    const CornerStats st = measure("webot_camera.yaml", 15, tools::Detector::kClassic, noise);
    EXPECT_EQ(st.found, 15);
    EXPECT_LT(st.mean_px, 0.06);
    EXPECT_LT(st.max_px, 0.3);
  }
  const CornerStats st = measure("rover_camera.yaml", 8, tools::Detector::kClassic, 0.0);
  EXPECT_EQ(st.found, 8);
  EXPECT_LT(st.mean_px, 0.06);
  EXPECT_LT(st.max_px, 0.3);
}

TEST(Detect, SectorBasedCornersAreRefinedAsWell) {
  // findChessboardCornersSB alone gives ~0.12 px here; with cornerSubPix after it, ~0.04 px.
  const CornerStats st = measure("webot_camera.yaml", 4, tools::Detector::kSectorBased, 0.0);
  EXPECT_EQ(st.found, 4);
  EXPECT_LT(st.mean_px, 0.06);
  EXPECT_LT(st.max_px, 0.3);
}

TEST(Detect, AutoFallsBackToSectorBasedOnSmallBoards) {
  // A far, tilted board (squares ~10 px): the classic detector misses it, sb finds it.
  const BoardRenderer renderer(presetCamera("webot_camera.yaml"));
  BoardPose pose;
  pose.t = {-0.12, -0.07, 1.5};
  const double a = 0.5;
  pose.R = {1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a)};
  const cv::Mat img = renderer.render(kBoard, pose);
  EXPECT_TRUE(tools::detectBoard(img, kBoard, tools::Detector::kClassic).empty());
  const auto corners = tools::detectBoard(img, kBoard, tools::Detector::kAuto);
  ASSERT_EQ(corners.size(), 54u);
  CornerStats st;
  double sum = 0.0;
  int n = 0;
  addErrors(corners, renderer.trueCorners(kBoard, pose), st, sum, n);
  EXPECT_LT(sum / n, 0.1);
  EXPECT_LT(st.max_px, 0.3);
}

TEST(Detect, AWrongCornerCountIsNotFound) {
  const BoardRenderer renderer(presetCamera("webot_camera.yaml"));
  const cv::Mat img = renderer.render(kBoard, renderer.variedPoses(kBoard, 1)[0]);
  EXPECT_EQ(tools::detectBoard(img, kBoard, tools::Detector::kClassic).size(), 54u);
  EXPECT_TRUE(tools::detectBoard(img, {8, 6, 0.03}, tools::Detector::kClassic).empty());
  EXPECT_TRUE(tools::detectBoard(img, {10, 7, 0.03}, tools::Detector::kClassic).empty());
  // Rows and columns swapped is the same board turned by 90 degrees: found.
  EXPECT_EQ(tools::detectBoard(img, {6, 9, 0.03}, tools::Detector::kClassic).size(), 54u);
}

}  // namespace
}  // namespace clickgo::test
