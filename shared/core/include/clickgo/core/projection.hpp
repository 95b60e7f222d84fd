#pragma once
/// @file projection.hpp
/// @brief Pixel -> floor and floor -> pixel (paper eq. 3-5), and overlay projection.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "clickgo/core/camera_model.hpp"
#include "clickgo/core/types.hpp"

namespace clickgo::core {

/// @brief Why a click or a floor point is refused. The names are the contract's codes
/// (docs/CONTRACT.md §Goals and refusals).
enum class Refusal {
  none,
  outside_image,
  above_horizon,
  beyond_range,
  behind_camera,
  on_obstacle,
  stale_frame,
  unreachable,
};

/// @brief The contract's code ("outside_image", ...); "ok" for none.
std::string_view refusalCode(Refusal r);
/// @brief Plain-language sentence for an operator ("That point is above the horizon").
std::string_view refusalMessage(Refusal r);
/// @brief The same sentence with the range limit written in, for beyond_range
/// ("Too far: clicks must be within 6.0 m of the robot"); other codes as refusalMessage(r).
std::string refusalMessage(Refusal r, double max_range_m);
/// @brief Parses a code back; nullopt for an unknown string.
std::optional<Refusal> refusalFromCode(std::string_view code);

/// @brief Result of pixel -> floor.
struct FloorHit {
  Refusal refusal = Refusal::none;
  Eigen::Vector2d point_m = Eigen::Vector2d::Zero();  ///< base frame, valid when ok()
  bool ok() const { return refusal == Refusal::none; }
};

/// @brief Result of floor -> pixel.
struct PixelHit {
  Refusal refusal = Refusal::none;
  Pixel pixel;
  bool ok() const { return refusal == Refusal::none; }
};

/// @brief A projected overlay: polylines in pixels, clipped at the image border and at a
/// near plane in front of the camera. A polygon may split into several pieces.
using PixelPolylines = std::vector<std::vector<Pixel>>;

/// @brief Projects between the image of one camera pose and the floor z = 0.
class Projector {
 public:
  /// @param camera the camera model
  /// @param base_T_optical camera pose in the base frame (CameraRig::baseToOptical)
  /// @param max_range_m clicks farther than this (horizontal distance from the base origin)
  ///        are refused as beyond_range
  Projector(const CameraModel& camera, const Eigen::Isometry3d& base_T_optical, double max_range_m);

  /// @brief Pixel -> floor point (paper eq. 3-5). Refusals, in this order:
  /// outside_image (pixel not in [0, w) x [0, h), or where the lens model cannot be
  /// inverted), above_horizon (the ray does not go down, or meets z = 0 behind the camera),
  /// beyond_range (farther than max_range_m from the base origin; point_m is still set).
  FloorHit pixelToFloor(const Pixel& p) const;
  /// @brief Floor point -> pixel. behind_camera when the point is not in front of the
  /// camera; outside_image when it projects outside the image or beyond the lens model's
  /// valid region (the pixel is still set, except for behind_camera).
  PixelHit floorToPixel(const Eigen::Vector2d& floor_m) const;
  /// @brief Projects a closed polygon (closed=true) or a polyline on the floor into the
  /// image, densified so that lens distortion bends straight edges correctly.
  PixelPolylines projectFloorPolyline(const Polygon2D& floor_m, bool closed) const;

  /// @brief Near plane of the overlay clipping (optical z, metres).
  static constexpr double kNearPlaneM = 0.05;
  /// @brief Overlay edges are sampled at least this densely on the floor (metres).
  static constexpr double kDensifyStepM = 0.02;

  const CameraModel& camera() const { return camera_; }
  const Eigen::Isometry3d& baseToOptical() const { return base_T_optical_; }
  double maxRange() const { return max_range_m_; }

 private:
  CameraModel camera_;
  Eigen::Isometry3d base_T_optical_;
  Eigen::Isometry3d optical_T_base_;
  double max_range_m_;
};

}  // namespace clickgo::core
