#pragma once
/// @file goal_check.hpp
/// @brief The click checks shared by the agent (goal pipeline) and the console (hover).

#include <vector>

#include "clickgo/core/projection.hpp"
#include "clickgo/core/types.hpp"

namespace clickgo::core {

/// @brief A lidar scan expressed in the base frame the click is projected in.
struct LidarView {
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();  ///< sensor position, base frame
  std::vector<double> angles_rad;                      ///< beam directions in the base frame
  std::vector<double> ranges_m;                        ///< NaN or <= 0 = no return
  double range_max_m = 6.0;
};

/// @brief Builds a LidarView: scan taken at sensor pose `sensor_in_base` (base frame at
/// scan time), re-expressed in another base frame with `target_T_scanbase`.
LidarView makeLidarView(const std::vector<double>& angles_rad, const std::vector<double>& ranges_m,
                        double range_max_m, const Pose2D& sensor_in_base,
                        const Pose2D& target_T_scanbase = Pose2D{});

struct GoalCheckOptions {
  double obstacle_margin_m = 0.05;  ///< a return this much before the point blocks it
};

/// @brief Pixel -> floor with every image refusal, then on_obstacle against the scan:
/// refused if a beam toward the point returns before it, or a lidar point lies inside the
/// footprint placed at the point (with heading yaw_rad in the base frame).
FloorHit checkClick(const Projector& projector, const Pixel& pixel, const LidarView* scan,
                    const Polygon2D& footprint_m, double yaw_rad = 0.0,
                    const GoalCheckOptions& options = {});

/// @brief The floor-point part of checkClick (for a point already on the floor).
Refusal checkFloorPoint(const Eigen::Vector2d& point_m, const LidarView& scan,
                        const Polygon2D& footprint_m, double yaw_rad,
                        const GoalCheckOptions& options = {});

}  // namespace clickgo::core
