#pragma once
// Shared helpers of the core tests: test cameras, OpenCV conversions, temp files.

#include <opencv2/core.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "clickgo/core/camera_model.hpp"
#include "clickgo/core/robot_config.hpp"
#include "temp_dir.hpp"

namespace clickgo::test {

/// Path of a file in resources/robots.
std::string robotFile(const std::string& name);

/// A named camera used by the OpenCV comparisons.
struct TestCamera {
  std::string name;
  core::CameraIntrinsics k;
};
/// GoogleTest prints a parameter with this (else its raw bytes, heap addresses included, end
/// up in every ctest test name).
inline void PrintTo(const TestCamera& c, std::ostream* os) {
  *os << c.name;
}

/// Several cameras: the presets' calibrations plus synthetic k1 = +0.4 and -0.4 ones.
std::vector<TestCamera> testCameras();

cv::Matx33d cameraMatrix(const core::CameraIntrinsics& k);
std::vector<double> distCoeffs(const core::CameraIntrinsics& k);

/// OpenCV's forward projection of an ideal normalized point (cv::projectPoints).
cv::Point2d cvProjectNormalized(const core::CameraIntrinsics& k, double x, double y);

/// OpenCV's undistortion with tight criteria (COUNT+EPS, 200, 1e-12), normalized result.
cv::Point2d cvUndistortNormalized(const core::CameraIntrinsics& k, double u, double v);

using test_support::TempDir;

/// Reads a whole file.
std::string readFile(const std::string& path);

}  // namespace clickgo::test
