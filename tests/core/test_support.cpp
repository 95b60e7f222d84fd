#include "test_support.hpp"

#include <unistd.h>

#include <fstream>
#include <opencv2/calib3d.hpp>
#include <sstream>
#include <stdexcept>

namespace clickgo::test {

std::string robotFile(const std::string& name) {
  return std::string(CLICKGO_ROBOTS_DIR) + "/" + name;
}

std::vector<TestCamera> testCameras() {
  std::vector<TestCamera> cams;
  for (const char* f :
       {"webot_camera.yaml", "rover_camera.yaml", "sidecam_camera.yaml", "telecam_camera.yaml"}) {
    cams.push_back({f, core::loadCameraInfo(robotFile(f))});
  }
  core::CameraIntrinsics barrel;
  barrel.camera_name = "synthetic_k1_minus0.4";
  barrel.width_px = 640;
  barrel.height_px = 480;
  barrel.fx = 800.0;
  barrel.fy = 805.0;
  barrel.cx = 322.0;
  barrel.cy = 236.0;
  barrel.distortion = {-0.4, 0.0, 0.001, -0.001, 0.0};
  cams.push_back({barrel.camera_name, barrel});
  core::CameraIntrinsics pin = barrel;
  pin.camera_name = "synthetic_k1_plus0.4";
  pin.fx = 500.0;
  pin.fy = 498.0;
  pin.distortion = {0.4, 0.0, -0.0015, 0.001, 0.0};
  cams.push_back({pin.camera_name, pin});
  core::CameraIntrinsics wide = barrel;
  wide.camera_name = "synthetic_1280x720_k1_minus0.35";
  wide.width_px = 1280;
  wide.height_px = 720;
  wide.fx = 900.0;
  wide.fy = 900.0;
  wide.cx = 640.0;
  wide.cy = 360.0;
  wide.distortion = {-0.35, 0.12, 0.0, 0.0, -0.02};
  cams.push_back({wide.camera_name, wide});
  return cams;
}

cv::Matx33d cameraMatrix(const core::CameraIntrinsics& k) {
  return cv::Matx33d(k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0);
}

std::vector<double> distCoeffs(const core::CameraIntrinsics& k) {
  return std::vector<double>(k.distortion.begin(), k.distortion.end());
}

cv::Point2d cvProjectNormalized(const core::CameraIntrinsics& k, double x, double y) {
  std::vector<cv::Point3d> obj{cv::Point3d(x, y, 1.0)};
  std::vector<cv::Point2d> img;
  cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cameraMatrix(k), distCoeffs(k),
                    img);
  return img[0];
}

cv::Point2d cvUndistortNormalized(const core::CameraIntrinsics& k, double u, double v) {
  std::vector<cv::Point2d> src{cv::Point2d(u, v)};
  std::vector<cv::Point2d> dst;
  cv::undistortPoints(
      src, dst, cameraMatrix(k), distCoeffs(k), cv::noArray(), cv::noArray(),
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-12));
  return dst[0];
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace clickgo::test
