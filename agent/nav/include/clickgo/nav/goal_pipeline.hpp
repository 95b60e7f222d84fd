#pragma once
/// @file goal_pipeline.hpp
/// @brief Click -> goal (docs/CONTRACT.md §Goals and refusals): frame store, projection with
/// the frame's joints and the pose at its capture, every refusal code, the goal held in the
/// odometry frame.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>

#include "clickgo/agent/robot_driver.hpp"
#include "clickgo/core/camera_rig.hpp"
#include "clickgo/core/robot_config.hpp"
#include "clickgo/nav/controller.hpp"
#include "clickgo/nav/localizer.hpp"

namespace clickgo::nav {

/// @brief What is kept of a camera frame: its capture stamp and joints.
struct FrameInfo {
  double stamp_s = 0.0;
  core::JointValues joints_deg;
};

/// @brief frame id -> (stamp, joints), bounded in size and age.
class FrameStore {
 public:
  explicit FrameStore(std::size_t capacity = 256) : capacity_(capacity) {}
  void add(std::uint64_t frame_id, FrameInfo info);
  std::optional<FrameInfo> find(std::uint64_t frame_id) const;
  /// @brief Drops frames older than now_s - keep_s.
  void prune(double now_s, double keep_s);
  std::size_t size() const { return frames_.size(); }

 private:
  std::size_t capacity_;
  std::map<std::uint64_t, FrameInfo> frames_;
};

/// @brief Everything a click is checked against.
struct ClickContext {
  const core::RobotConfig* robot = nullptr;
  const core::CameraRig* rig = nullptr;
  const FrameStore* frames = nullptr;
  const Localizer* localizer = nullptr;
  const agent::LidarScan* scan = nullptr;  ///< latest scan (may be null)
  double now_s = 0.0;
  double stale_frame_s = 2.0;
  double clearance_margin_m = 0.03;  ///< footprint grown by this must be free (unreachable)
};

/// @brief Projects and checks a click. Never throws; non-finite input is refused.
GoalResult evaluateClick(const ClickGoal& goal, const ClickContext& ctx);

/// @brief Checks a goal already in the odometry frame against the latest scan
/// (on_obstacle / unreachable). `pose_now` is the corrected pose now.
GoalResult evaluateOdomGoal(const core::Pose2D& goal_odom, const core::Pose2D& pose_now,
                            const ClickContext& ctx);

}  // namespace clickgo::nav
