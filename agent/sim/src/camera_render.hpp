#pragma once
/// @file camera_render.hpp
/// @brief Internal: the simulated camera. Per-pixel ray casting through a precomputed
/// undistortion map (cv::undistortPoints of every pixel), so that the image follows OpenCV's
/// own distortion model exactly; obstacles are culled per 16x16 tile.

#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "clickgo/core/camera_model.hpp"
#include "scene.hpp"

namespace clickgo::sim::detail {

/// @brief K and D of an intrinsics struct as OpenCV matrices.
cv::Matx33d cameraMatrix(const core::CameraIntrinsics& k);
cv::Mat distortionVector(const core::CameraIntrinsics& k);

/// @brief Largest normalized radius seen by the image border (undistorted): points farther
/// off-axis are outside the image, whatever the distortion polynomial says.
double fieldRadius(const core::CameraIntrinsics& k);

/// @brief cv::projectPoints of one world point; nullopt when behind the camera, beyond the
/// field radius, or outside [0, w-1] x [0, h-1].
std::optional<core::Pixel> projectWithOpenCv(const core::CameraIntrinsics& k, double field_radius,
                                             const Eigen::Isometry3d& world_T_optical,
                                             const Eigen::Vector3d& point_world);

/// @brief Renders frames of one (true) camera.
class CameraRenderer {
 public:
  explicit CameraRenderer(const core::CameraIntrinsics& k);
  /// @brief A renderer for these intrinsics, shared by every simulator of the process that
  /// uses the same ones (building the undistortion map takes about 0.1 s).
  static std::shared_ptr<const CameraRenderer> shared(const core::CameraIntrinsics& k);

  int width() const { return width_; }
  int height() const { return height_; }

  /// @brief Renders the scene seen from world_T_optical into bgr (8UC3, allocated if needed).
  void render(const Scene& scene, const std::vector<FloorMark>& marks,
              const Eigen::Isometry3d& world_T_optical, cv::Mat& bgr) const;

 private:
  struct Tile {
    int u0, v0, u1, v1;
    float axis[3];     ///< unit ray of the tile centre (optical frame)
    float half_angle;  ///< cone containing every pixel ray of the tile
  };
  int width_ = 0;
  int height_ = 0;
  float focal_px_ = 500.f;
  std::vector<float> ray_x_;  ///< undistorted normalized x per pixel (row major)
  std::vector<float> ray_y_;
  std::vector<Tile> tiles_;
};

}  // namespace clickgo::sim::detail
