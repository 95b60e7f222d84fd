#pragma once
// Shared helpers of the core tests: test cameras, OpenCV conversions, temp files.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "clickgo/core/camera_model.hpp"
#include "clickgo/core/robot_config.hpp"

namespace clickgo::test {

/// Path of a file in resources/robots.
std::string robotFile(const std::string& name);

/// A named camera used by the OpenCV comparisons.
struct TestCamera {
  std::string name;
  core::CameraIntrinsics k;
};

/// Several cameras: the presets' calibrations plus synthetic k1 = +0.4 and -0.4 ones.
std::vector<TestCamera> testCameras();

cv::Matx33d cameraMatrix(const core::CameraIntrinsics& k);
std::vector<double> distCoeffs(const core::CameraIntrinsics& k);

/// OpenCV's forward projection of an ideal normalized point (cv::projectPoints).
cv::Point2d cvProjectNormalized(const core::CameraIntrinsics& k, double x, double y);

/// OpenCV's undistortion with tight criteria (COUNT+EPS, 200, 1e-12), normalized result.
cv::Point2d cvUndistortNormalized(const core::CameraIntrinsics& k, double u, double v);

/// A scratch directory removed at destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  /// Writes `text` to path()/name and returns the full path.
  std::string write(const std::string& name, const std::string& text) const;

 private:
  std::string path_;
};

/// Reads a whole file.
std::string readFile(const std::string& path);

}  // namespace clickgo::test
