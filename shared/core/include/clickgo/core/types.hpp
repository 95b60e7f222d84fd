#pragma once
/// @file types.hpp
/// @brief Small geometric value types shared by every ClickGo library (no Qt, no DDS).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

namespace clickgo::core {

/// @brief A planar pose: position in metres, heading in radians (CCW from +x).
struct Pose2D {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

/// @brief a ⊕ b: b expressed in a's frame, returned in a's parent frame.
Pose2D compose(const Pose2D& a, const Pose2D& b);
/// @brief ⊖a: the inverse pose, so that compose(inverse(a), a) is the identity.
Pose2D inverse(const Pose2D& a);
/// @brief Transforms a point given in pose p's frame into p's parent frame.
Eigen::Vector2d transformPoint(const Pose2D& p, const Eigen::Vector2d& local);
/// @brief Wraps an angle to (-pi, pi].
double wrapAngle(double angle_rad);

constexpr double kPi = 3.14159265358979323846;
constexpr double degToRad(double deg) {
  return deg * kPi / 180.0;
}
constexpr double radToDeg(double rad) {
  return rad * 180.0 / kPi;
}

/// @brief Joint values by joint name, in degrees.
using JointValues = std::map<std::string, double>;

/// @brief A polygon or polyline on the floor (metres).
using Polygon2D = std::vector<Eigen::Vector2d>;

/// @brief Even-odd point-in-polygon test, for any simple polygon of either orientation (a
/// point exactly on an edge may count either way).
bool pointInPolygon(const Polygon2D& polygon, const Eigen::Vector2d& point);

/// @brief A pixel position (u right, v down), in pixels.
struct Pixel {
  double u = 0.0;
  double v = 0.0;
};

}  // namespace clickgo::core
