// The library's checks on a result: degenerate results refused, advice for poor ones, the
// board argument, the YAML writer.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "calibrate_test_util.hpp"
#include "calibration.hpp"
#include "clickgo/core/robot_config.hpp"

namespace clickgo::test {
namespace {

bool anyContains(const std::vector<std::string>& lines, const std::string& part) {
  for (const auto& l : lines) {
    if (l.find(part) != std::string::npos) {
      return true;
    }
  }
  return false;
}

/// A good result: the webot camera, 12 views of 0.1 px, tilted, full coverage.
tools::CalibrationResult goodResult() {
  tools::CalibrationResult r;
  r.width_px = 640;
  r.height_px = 480;
  r.fx = 532.5;
  r.fy = 531.9;
  r.cx = 321.8;
  r.cy = 238.6;
  r.distortion = {-0.118, 0.071, 0.0006, -0.0004, -0.012};
  r.intrinsics_std = {0.4, 0.4, 0.5, 0.5};
  r.rms_px = 0.1;
  r.view_rms_px.assign(12, 0.1);
  r.view_tilt_deg.assign(12, 30.0);
  r.projection = {520, 0, 321, 0, 0, 524, 238, 0, 0, 0, 1, 0};
  return r;
}

tools::Coverage fullCoverage() {
  tools::Coverage c;
  c.cell_corners.fill(50);
  c.max_radius_fraction = 0.9;
  return c;
}

std::vector<std::string> names(size_t n) {
  std::vector<std::string> v;
  for (size_t i = 0; i < n; ++i) {
    v.push_back("img" + std::to_string(i + 1) + ".png");
  }
  return v;
}

TEST(CalibrationChecks, AGoodResultPassesWithoutAdvice) {
  const tools::CalibrationResult r = goodResult();
  EXPECT_TRUE(tools::degenerateReasons(r, 2.0).empty());
  const auto w = tools::qualityWarnings(r, fullCoverage(), names(12));
  EXPECT_TRUE(w.empty()) << w.front();
}

TEST(CalibrationChecks, DegenerateResultsAreRefusedWithAReason) {
  tools::CalibrationResult r = goodResult();
  r.fx = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(anyContains(tools::degenerateReasons(r, 2.0), "not finite"));
  r = goodResult();
  r.distortion[4] = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(anyContains(tools::degenerateReasons(r, 2.0), "not finite"));
  r = goodResult();
  r.fy = -3.0;
  EXPECT_TRUE(anyContains(tools::degenerateReasons(r, 2.0), "focal lengths are not positive"));
  r = goodResult();
  r.cx = 700.0;
  EXPECT_TRUE(anyContains(tools::degenerateReasons(r, 2.0), "principal point (700.0, 238.6)"));
  r = goodResult();
  r.rms_px = 2.5;
  EXPECT_TRUE(anyContains(tools::degenerateReasons(r, 2.0), "RMS reprojection error 2.50 px"));
  EXPECT_TRUE(tools::degenerateReasons(r, 3.0).empty());
}

TEST(CalibrationChecks, PoorDataGetsAdviceThatSaysWhatToDo) {
  tools::CalibrationResult r = goodResult();
  tools::Coverage c = fullCoverage();
  c.cell_corners[0] = 0;
  c.cell_corners[8] = 0;
  auto w = tools::qualityWarnings(r, c, names(12));
  EXPECT_TRUE(anyContains(w, "no board corners in the top-left, bottom-right part")) << w.front();
  EXPECT_TRUE(anyContains(w, "Take more pictures with the board near those edges"));

  c = fullCoverage();
  c.max_radius_fraction = 0.5;
  EXPECT_TRUE(anyContains(tools::qualityWarnings(r, c, names(12)), "only 50 % of the way"));

  r.view_tilt_deg.assign(12, 5.0);
  EXPECT_TRUE(anyContains(tools::qualityWarnings(r, fullCoverage(), names(12)), "Tilt the board"));

  r = goodResult();
  r.view_rms_px[6] = 1.5;
  w = tools::qualityWarnings(r, fullCoverage(), names(12));
  EXPECT_TRUE(anyContains(w, "img7.png: reprojection error 1.50 px")) << w.front();

  r = goodResult();
  r.view_rms_px.resize(6);
  r.view_tilt_deg.resize(6);
  EXPECT_TRUE(anyContains(tools::qualityWarnings(r, fullCoverage(), names(6)), "only 6 usable"));

  r = goodResult();
  r.intrinsics_std[0] = 20.0;
  EXPECT_TRUE(anyContains(tools::qualityWarnings(r, fullCoverage(), names(12)),
                          "focal length is uncertain"));

  r = goodResult();
  r.fy = 600.0;
  EXPECT_TRUE(
      anyContains(tools::qualityWarnings(r, fullCoverage(), names(12)), "fx and fy differ"));
}

TEST(CalibrationChecks, ALensModelThatFoldsInsideTheImageIsWarned) {
  // Strong barrel k1 alone, no k2: the model turns back before the corners of a wide image.
  tools::CalibrationResult r = goodResult();
  r.width_px = 1280;
  r.height_px = 720;
  r.fx = r.fy = 902.0;
  r.cx = 640.0;
  r.cy = 360.0;
  r.distortion = {-0.5, 0.0, 0.0, 0.0, 0.0};
  EXPECT_TRUE(anyContains(tools::qualityWarnings(r, fullCoverage(), names(12)), "folds back"));
  r.distortion = {-0.35, 0.14, 0.0008, -0.0005, -0.025};  // the rover's real lens
  EXPECT_FALSE(anyContains(tools::qualityWarnings(r, fullCoverage(), names(12)), "folds back"));
}

TEST(CalibrationChecks, BoardSizes) {
  int cols = 0;
  int rows = 0;
  std::string why;
  EXPECT_TRUE(tools::parseBoardSize("9x6", cols, rows, why));
  EXPECT_EQ(cols, 9);
  EXPECT_EQ(rows, 6);
  EXPECT_TRUE(tools::parseBoardSize("7X5", cols, rows, why));
  EXPECT_EQ(cols, 7);
  for (const char* bad : {"", "9", "x6", "9x", "9x6x", "-9x6", "9x+6", "9.5x6", " 9x6", "9x1"}) {
    EXPECT_FALSE(tools::parseBoardSize(bad, cols, rows, why)) << bad;
    EXPECT_NE(why.find(bad), std::string::npos) << why;
  }
}

TEST(CalibrationChecks, TheYamlReadsBackExactlyWithTheCoreLoader) {
  tools::CalibrationResult r = goodResult();
  r.fx = 532.123456789;
  r.distortion = {-0.1181234567, 7.1e-5, 1e-12, -0.0, 0.012};
  TempDir dir;
  for (const std::string name : {"webot_head", "head cam: left", "\"quoted\" #1", "yes", "123"}) {
    const std::string path = dir.file("cam.yaml");
    std::ofstream(path) << tools::cameraInfoYaml(r, name, {"first line", "second line"});
    const core::CameraIntrinsics k = core::loadCameraInfo(path);
    EXPECT_EQ(k.camera_name, name);
    EXPECT_EQ(k.width_px, 640);
    EXPECT_EQ(k.height_px, 480);
    EXPECT_NEAR(k.fx, r.fx, 1e-7);
    EXPECT_NEAR(k.fy, r.fy, 1e-7);
    EXPECT_NEAR(k.cx, r.cx, 1e-7);
    EXPECT_NEAR(k.cy, r.cy, 1e-7);
    for (size_t i = 0; i < 5; ++i) {
      EXPECT_NEAR(k.distortion[i], r.distortion[i], 1e-9 * (1.0 + std::abs(r.distortion[i])));
    }
    const std::string text = readFile(path);
    EXPECT_EQ(text.rfind("# first line\n# second line\nimage_width: 640\n", 0), 0u) << text;
    // YAML 1.1 (PyYAML, ROS's Python tools) needs a dot in the mantissa to read a float.
    EXPECT_NE(text.find("7.1e-05"), std::string::npos) << text;
    EXPECT_NE(text.find("1.0e-12"), std::string::npos) << text;
    EXPECT_EQ(text.find(" 1e-12"), std::string::npos) << text;
  }
}

}  // namespace
}  // namespace clickgo::test
