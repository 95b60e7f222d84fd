// Camera model against OpenCV: distortion (cv::projectPoints) and undistortion
// (cv::undistortPoints with tight criteria) over grids covering the whole image.
#include <gtest/gtest.h>

#include <cmath>

#include "clickgo/core/camera_model.hpp"
#include "test_support.hpp"

namespace clickgo::test {
namespace {

using core::CameraModel;
using core::Pixel;

/// Pixel grid over the whole image including the border rows/columns and the corners.
std::vector<Pixel> imageGrid(const core::CameraIntrinsics& k, int step_px) {
  std::vector<Pixel> g;
  const double w = k.width_px;
  const double h = k.height_px;
  std::vector<double> us;
  std::vector<double> vs;
  for (double u = 0.0; u < w; u += step_px) {
    us.push_back(u);
  }
  us.push_back(w - 1e-6);
  for (double v = 0.0; v < h; v += step_px) {
    vs.push_back(v);
  }
  vs.push_back(h - 1e-6);
  for (double v : vs) {
    for (double u : us) {
      g.push_back({u, v});
    }
  }
  return g;
}

class CameraVsOpenCv : public ::testing::TestWithParam<TestCamera> {};

TEST_P(CameraVsOpenCv, DistortMatchesProjectPoints) {
  const auto& k = GetParam().k;
  const CameraModel cam(k);
  double max_err = 0.0;
  for (double y = -0.6; y <= 0.6; y += 0.05) {
    for (double x = -0.8; x <= 0.8; x += 0.05) {
      if (!cam.inValidRegion({x, y})) {
        continue;
      }
      const Pixel ours = cam.normalizedToPixel({x, y});
      const cv::Point2d ref = cvProjectNormalized(k, x, y);
      max_err = std::max(max_err, std::hypot(ours.u - ref.x, ours.v - ref.y));
    }
  }
  EXPECT_LT(max_err, 1e-9) << GetParam().name;
}

TEST_P(CameraVsOpenCv, UndistortReprojectsWithinMilliPixelEverywhere) {
  const auto& k = GetParam().k;
  const CameraModel cam(k);
  double max_err = 0.0;
  int max_iterations = 0;
  for (const Pixel& p : imageGrid(k, 8)) {
    const auto n = cam.pixelToNormalized(p);
    ASSERT_TRUE(n.has_value()) << GetParam().name << " at " << p.u << "," << p.v;
    max_iterations = std::max(max_iterations, CameraModel::lastIterations());
    const cv::Point2d back = cvProjectNormalized(k, n->x(), n->y());
    max_err = std::max(max_err, std::hypot(back.x - p.u, back.y - p.v));
  }
  EXPECT_LT(max_err, 1e-3) << GetParam().name;
  EXPECT_LE(max_iterations, 12) << GetParam().name;
}

TEST_P(CameraVsOpenCv, UndistortRecoversKnownIdealPoints) {
  // Ground truth: ideal points, distorted by OpenCV, must come back to within 1e-3 px.
  const auto& k = GetParam().k;
  const CameraModel cam(k);
  double max_err_px = 0.0;
  int n_inside = 0;
  for (double y = -0.8; y <= 0.8; y += 0.01) {
    for (double x = -1.0; x <= 1.0; x += 0.01) {
      if (!cam.inValidRegion({x, y})) {
        continue;
      }
      const cv::Point2d px = cvProjectNormalized(k, x, y);
      if (!cam.contains({px.x, px.y})) {
        continue;
      }
      ++n_inside;
      const auto n = cam.pixelToNormalized({px.x, px.y});
      ASSERT_TRUE(n.has_value());
      max_err_px = std::max(max_err_px, std::hypot((n->x() - x) * k.fx, (n->y() - y) * k.fy));
    }
  }
  EXPECT_GT(n_inside, 500);
  EXPECT_LT(max_err_px, 1e-3) << GetParam().name;
}

TEST_P(CameraVsOpenCv, UndistortAgreesWithTightOpenCv) {
  const auto& k = GetParam().k;
  const CameraModel cam(k);
  double max_diff_px = 0.0;
  int compared = 0;
  for (const Pixel& p : imageGrid(k, 16)) {
    const cv::Point2d ref = cvUndistortNormalized(k, p.u, p.v);
    // Compare only where OpenCV's own fixed-point iteration converged.
    const cv::Point2d ref_back = cvProjectNormalized(k, ref.x, ref.y);
    if (std::hypot(ref_back.x - p.u, ref_back.y - p.v) > 1e-4) {
      continue;
    }
    ++compared;
    const auto n = cam.pixelToNormalized(p);
    ASSERT_TRUE(n.has_value());
    max_diff_px =
        std::max(max_diff_px, std::hypot((n->x() - ref.x) * k.fx, (n->y() - ref.y) * k.fy));
  }
  EXPECT_GT(compared, 100) << GetParam().name;
  EXPECT_LT(max_diff_px, 1e-3) << GetParam().name;
}

INSTANTIATE_TEST_SUITE_P(Cameras, CameraVsOpenCv, ::testing::ValuesIn(testCameras()),
                         [](const auto& test_param) {
                           std::string s = test_param.param.name;
                           for (char& c : s) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) {
                               c = '_';
                             }
                           }
                           return s;
                         });

core::CameraIntrinsics strongBarrel() {
  core::CameraIntrinsics k;
  k.width_px = 640;
  k.height_px = 480;
  k.fx = k.fy = 800.0;
  k.cx = 320.0;
  k.cy = 240.0;
  k.distortion = {-0.4, 0.0, 0.0, 0.0, 0.0};
  return k;
}

TEST(CameraModel, FoldOfTheLensModelIsFound) {
  // g(r) = r (1 - 0.4 r^2) stops increasing at r^2 = 1 / 1.2.
  const CameraModel cam(strongBarrel());
  EXPECT_NEAR(cam.maxValidRadius(), std::sqrt(1.0 / 1.2), 1e-9);
  EXPECT_TRUE(cam.inValidRegion({0.5, 0.5}));
  EXPECT_FALSE(cam.inValidRegion({0.8, 0.5}));
}

TEST(CameraModel, ReportsNonConvergenceBeyondTheFold) {
  // The largest distorted radius this lens can produce is about 0.609; 0.75 has no
  // preimage on the physical branch.
  const CameraModel cam(strongBarrel());
  EXPECT_FALSE(cam.undistort({0.75, 0.0}).has_value());
  EXPECT_FALSE(cam.undistort({0.5, 0.5}).has_value());
  EXPECT_TRUE(cam.undistort({0.55, 0.0}).has_value());
  EXPECT_FALSE(cam.undistort({std::nan(""), 0.0}).has_value());
}

TEST(CameraModel, ToleranceIsConfigurableAndHonoured) {
  CameraModel cam(testCameras()[1].k);  // rover, k1 = -0.35
  cam.setUndistortTolerancePx(1e-7);
  const Pixel corner{0.0, 0.0};
  const auto n = cam.pixelToNormalized(corner);
  ASSERT_TRUE(n.has_value());
  const cv::Point2d back = cvProjectNormalized(cam.intrinsics(), n->x(), n->y());
  EXPECT_LT(std::hypot(back.x - corner.u, back.y - corner.v), 1e-7);
  EXPECT_THROW(cam.setUndistortTolerancePx(0.0), std::invalid_argument);
}

TEST(CameraModel, ContainsIsHalfOpen) {
  const CameraModel cam(strongBarrel());
  EXPECT_TRUE(cam.contains({0.0, 0.0}));
  EXPECT_TRUE(cam.contains({639.999, 479.999}));
  EXPECT_FALSE(cam.contains({640.0, 10.0}));
  EXPECT_FALSE(cam.contains({10.0, 480.0}));
  EXPECT_FALSE(cam.contains({-0.001, 10.0}));
  EXPECT_FALSE(cam.contains({std::nan(""), 10.0}));
}

TEST(CameraModel, ProjectRefusesPointsBehind) {
  const CameraModel cam(strongBarrel());
  EXPECT_FALSE(cam.project({0.0, 0.0, 0.0}).has_value());
  EXPECT_FALSE(cam.project({0.1, 0.0, -1.0}).has_value());
  const auto p = cam.project({0.0, 0.0, 2.0});
  ASSERT_TRUE(p.has_value());
  EXPECT_DOUBLE_EQ(p->u, 320.0);
  EXPECT_DOUBLE_EQ(p->v, 240.0);
}

}  // namespace
}  // namespace clickgo::test
