#pragma once
// Synthetic checkerboard pictures through a KNOWN camera, for the clickgo-calibrate tests.
//
// Rendering is by inverse mapping: every sub-pixel sample (3x3 per pixel by default) is
// undistorted to a ray with the core's iterative pixel -> normalized step (accurate to 1e-3 px),
// the ray meets the board plane, and the square it hits decides black or white; the samples
// are averaged (anti-aliasing), so corners have meaningful subpixel positions.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "calibration.hpp"
#include "clickgo/core/camera_model.hpp"

namespace clickgo::test {

/// Board -> camera optical frame: X_cam = R * X_board + t (metres).
struct BoardPose {
  cv::Matx33d R = cv::Matx33d::eye();
  cv::Vec3d t{0.0, 0.0, 1.0};
};

/// Intrinsics of resources/robots/NAME (a camera_info file), read with the core's loader.
core::CameraIntrinsics presetCamera(const std::string& name);

class BoardRenderer {
 public:
  /// Precomputes the ray of every sample of the camera's image (done once per camera).
  BoardRenderer(const core::CameraIntrinsics& k, int supersample = 3);

  const core::CameraIntrinsics& camera() const { return model_.intrinsics(); }
  /// Gray picture of `board` (one square of white border, grey background) at `pose`, with
  /// Gaussian pixel noise of sigma `noise_gray` gray levels (seeded).
  cv::Mat render(const tools::BoardSpec& board, const BoardPose& pose, double noise_gray = 0.0,
                 unsigned seed = 1) const;
  /// The true pixel of every inner corner, in boardObjectPoints() order.
  std::vector<cv::Point2f> trueCorners(const tools::BoardSpec& board, const BoardPose& pose) const;
  /// ~`count` varied poses (centre, corners and edges of the image, tilts up to ~40 deg), each
  /// moved back until the whole board and its border are inside the image.
  std::vector<BoardPose> variedPoses(const tools::BoardSpec& board, int count = 15) const;
  /// Like variedPoses, but the boards stay in the middle third of the image and face the
  /// camera (a poor data set).
  std::vector<BoardPose> centralPoses(const tools::BoardSpec& board, int count) const;

 private:
  struct PoseSpec {
    double u_frac, v_frac;          ///< where the board centre appears
    double ax_deg, ay_deg, az_deg;  ///< board rotation about camera x, y, z
    double width_frac;              ///< wanted board width / image width
  };
  BoardPose place(const tools::BoardSpec& board, const PoseSpec& spec) const;
  bool insideImage(const tools::BoardSpec& board, const BoardPose& pose) const;

  core::CameraModel model_;
  int n_;                    ///< samples per pixel side
  std::vector<float> rays_;  ///< x, y of each sample, row-major over the supersampled grid
};

}  // namespace clickgo::test
