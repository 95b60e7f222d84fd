#pragma once
/// @file localizer.hpp
/// @brief Localization without a map: wheel odometry corrected by lidar scan matching
/// (MRPT's ICP against a keyframe scan, keyframes renewed as the robot moves).
///
/// The corrected pose is correction ⊕ raw odometry. Each new scan is matched against the
/// keyframe with the odometry increment as the initial guess; a good match (goodness, a
/// bounded jump from the guess) updates the correction, a bad one is rejected and the
/// odometry increment is kept (fall back to odometry).

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "clickgo/agent/robot_driver.hpp"
#include "clickgo/core/types.hpp"
#include "clickgo/nav/pose_history.hpp"

namespace clickgo::nav {

/// @brief Tuning of the scan matcher.
struct LocalizerConfig {
  bool use_scan_matching = true;
  double keyframe_distance_m = 1.0;  ///< renew the keyframe after this much travel
  double keyframe_angle_rad = 0.6;   ///< ... or this much rotation
  double min_goodness = 0.55;        ///< ICP goodness (share of matched points) to accept
  double max_jump_m = 0.15;          ///< max difference between the guess and the match
  double max_jump_rad = 0.12;
  int min_points = 40;  ///< scans with fewer valid points are not matched
  double history_span_s = 10.0;
};

/// @brief Counters for logs and tests.
struct LocalizerStats {
  std::uint64_t scans = 0;
  std::uint64_t matched = 0;
  std::uint64_t rejected = 0;
  std::uint64_t keyframes = 0;
  double last_goodness = 0.0;
  double last_match_time_s = 0.0;  ///< wall time of the last ICP run
};

/// @brief Corrected odometry pose, now and in the past.
class Localizer {
 public:
  explicit Localizer(LocalizerConfig config = {});
  ~Localizer();
  Localizer(const Localizer&) = delete;
  Localizer& operator=(const Localizer&) = delete;

  /// @brief New wheel odometry (stamps must grow; non-finite samples are ignored).
  void onOdometry(const agent::OdometrySample& odom);
  /// @brief New scan: matched against the keyframe when scan matching is on.
  void onScan(const agent::LidarScan& scan);
  /// @brief Forgets everything (new trial).
  void reset();

  /// @brief Corrected pose at the newest odometry sample (identity before any).
  core::Pose2D pose() const;
  /// @brief Corrected pose at a past stamp (pose history), nullopt if not covered.
  std::optional<core::Pose2D> poseAt(double stamp_s) const;
  /// @brief Raw odometry pose at a stamp.
  std::optional<core::Pose2D> rawPoseAt(double stamp_s) const;
  /// @brief The correction: corrected = correction ⊕ raw.
  core::Pose2D correction() const;
  std::optional<agent::OdometrySample> latestOdometry() const;
  const LocalizerStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

using agent::scanPointsInBase;  // (it lives beside LidarScan, in the driver interface)

}  // namespace clickgo::nav
