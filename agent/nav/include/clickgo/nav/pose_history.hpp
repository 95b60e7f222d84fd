#pragma once
/// @file pose_history.hpp
/// @brief A ring buffer of stamped poses with interpolation, so that a click on an older
/// frame is projected with the pose at that frame's capture time.

#include <cstddef>
#include <deque>
#include <optional>

#include "clickgo/core/types.hpp"

namespace clickgo::nav {

/// @brief One stamped pose.
struct StampedPose {
  double stamp_s = 0.0;
  core::Pose2D pose;
};

/// @brief Poses ordered by stamp, kept for span_s seconds behind the newest one.
class PoseHistory {
 public:
  /// @param span_s how far back poses are kept
  /// @param max_extrapolation_s how far past the newest stamp at() still answers
  explicit PoseHistory(double span_s = 10.0, double max_extrapolation_s = 0.25);

  /// @brief Adds a pose. A stamp older than the newest is ignored (returns false), one equal
  /// to it replaces it; non-finite input is ignored.
  bool add(double stamp_s, const core::Pose2D& pose);
  /// @brief The pose at stamp_s: linear interpolation between neighbours (yaw along the
  /// shortest arc), linear extrapolation up to max_extrapolation_s past the newest sample;
  /// nullopt before the oldest sample, too far after the newest, or when empty.
  std::optional<core::Pose2D> at(double stamp_s) const;
  /// @brief The newest sample, if any.
  std::optional<StampedPose> latest() const;
  /// @brief The oldest stamp kept (nullopt when empty).
  std::optional<double> oldestStamp() const;
  std::size_t size() const { return samples_.size(); }
  bool empty() const { return samples_.empty(); }
  void clear() { samples_.clear(); }

 private:
  double span_s_;
  double max_extrapolation_s_;
  std::deque<StampedPose> samples_;
};

/// @brief Interpolates between two poses (t in [0,1]; values outside extrapolate).
core::Pose2D interpolatePose(const core::Pose2D& a, const core::Pose2D& b, double t);

}  // namespace clickgo::nav
