#pragma once
/// @file camera_model.hpp
/// @brief Pinhole camera with OpenCV's plumb_bob distortion (paper eq. 1-2).

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "clickgo/core/types.hpp"

namespace clickgo::core {

/// @brief Intrinsics as in a ROS camera_info file. Distortion order as OpenCV: k1 k2 p1 p2 k3.
struct CameraIntrinsics {
  std::string camera_name;
  int width_px = 0;
  int height_px = 0;
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  std::array<double, 5> distortion{};  ///< k1, k2, p1, p2, k3
};

/// @brief Forward and inverse camera projection on normalized coordinates.
///
/// Normalized coordinates are x = X/Z, y = Y/Z in the optical frame (x right, y down,
/// z forward). Undistortion is iterative (Newton) and accurate to 1e-3 px over the image.
class CameraModel {
 public:
  CameraModel() = default;
  explicit CameraModel(const CameraIntrinsics& intrinsics);

  const CameraIntrinsics& intrinsics() const { return k_; }
  int width() const { return k_.width_px; }
  int height() const { return k_.height_px; }
  bool contains(const Pixel& p) const;

  /// @brief Applies eq. 2 to an ideal normalized point.
  Eigen::Vector2d distort(const Eigen::Vector2d& normalized) const;
  /// @brief Inverse of distort(); nullopt if the iteration does not converge.
  std::optional<Eigen::Vector2d> undistort(const Eigen::Vector2d& distorted_normalized) const;
  /// @brief Pixel -> ideal normalized coordinates (nullopt if no convergence).
  std::optional<Eigen::Vector2d> pixelToNormalized(const Pixel& p) const;
  /// @brief Ideal normalized coordinates -> pixel (with distortion).
  Pixel normalizedToPixel(const Eigen::Vector2d& normalized) const;
  /// @brief Point in the optical frame -> pixel; nullopt when Z <= 0.
  std::optional<Pixel> project(const Eigen::Vector3d& point_optical) const;

  /// @brief Radius (normalized, undistorted) up to which the radial distortion is
  /// monotonic, i.e. where eq. 2 is invertible; +inf when it is monotonic everywhere.
  double maxValidRadius() const { return r_valid_; }
  /// @brief True when an ideal normalized point lies where eq. 2 is invertible (its
  /// distorted image is meaningful; beyond the fold the lens model folds back).
  bool inValidRegion(const Eigen::Vector2d& normalized) const;
  /// @brief Undistortion stops when re-distorting the estimate lands within this many
  /// pixels of the input (default 1e-4 px, so results are always within 1e-3 px).
  double undistortTolerancePx() const { return tol_px_; }
  void setUndistortTolerancePx(double tol_px);
  /// @brief Newton iterations used by the last undistort() call on this thread (for tests
  /// and benchmarks).
  static int lastIterations();

 private:
  void precompute();
  void buildGuessTable();

  CameraIntrinsics k_;
  double r_valid_ = 0.0;   ///< max valid undistorted normalized radius
  double r2_valid_ = 0.0;  ///< its square
  double rd_max_ = 0.0;    ///< distorted radius at r_valid_ (no solution beyond it)
  double tol_px_ = 1e-4;
  double tol2_px_ = 1e-8;  ///< squared tolerance, px^2
  /// Initial guess table: r / rd of the radial-only inverse, sampled uniformly in rd^2 on
  /// [0, guess_s_max_]; shared between copies.
  std::shared_ptr<const std::vector<double>> guess_table_;
  double guess_s_max_ = 0.0;
  double guess_inv_step_ = 0.0;
};

}  // namespace clickgo::core
