#pragma once
/// @file goal_refiner.hpp
/// @brief Refines a far clicked goal from closer frames while driving: a top-down
/// orthophoto of the floor around the goal, taken from the clicked frame (the template), is
/// found again by normalized cross-correlation in orthophotos of newer frames, whose
/// projection error is smaller (it grows with the distance squared).

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "clickgo/core/camera_rig.hpp"
#include "clickgo/core/types.hpp"

namespace clickgo::nav {

/// @brief Tuning of the goal refiner. min_score: two views of the same floor correlate at 0.93
/// and more under realistic noise; every weaker peak in the doors suites (0.6 to 0.91) moved the
/// goal the wrong way, by up to 12 cm: part of the window was not the same floor in both views
/// (a door jamb or wall seen from another side). No refinement is better than a biased one.
struct RefinerConfig {
  double min_click_distance_m = 2.5;   ///< engage only for clicks at least this far
  double template_size_m = 1.2;        ///< square template around the goal
  double search_margin_m = 0.24;       ///< the search region adds this on each side
  double resolution_m = 0.02;          ///< orthophoto cell
  double start_distance_m = 3.5;       ///< first refinement at or below this distance
  double stop_distance_m = 1.3;        ///< no refinement below this distance
  double step_m = 0.5;                 ///< refine each time the distance dropped by this
  double min_score = 0.92;             ///< NCC peak (why so high: above)
  double min_peak_gap = 0.08;          ///< peak minus the best score away from it
  double exclusion_m = 0.08;           ///< "away": farther than this from the peak
  double max_shift_m = 0.3;            ///< the goal moves at most this far from the click
  double min_overlap = 0.4;            ///< share of the template that must be compared
  double obstacle_clearance_m = 0.12;  ///< floor this close to a lidar point is masked
};

/// @brief One camera view: grey image, pose at capture (odometry frame), joints, and the
/// lidar obstacle points in the odometry frame (masked from the floor).
struct RefinerView {
  cv::Mat grey;  ///< 8UC1
  core::Pose2D pose_odom;
  core::JointValues joints_deg;
  std::vector<Eigen::Vector2d> obstacles_odom;
};

/// @brief A successful refinement.
struct Refinement {
  Eigen::Vector2d goal_odom = Eigen::Vector2d::Zero();  ///< new goal position
  Eigen::Vector2d shift_m = Eigen::Vector2d::Zero();    ///< from the previous goal
  double score = 0.0;                                   ///< NCC peak
  double second_score = 0.0;                            ///< best score away from the peak
};

/// @brief Orthophoto: float image (rows = odom y, cols = odom x) and its validity mask.
struct Orthophoto {
  cv::Mat image;  ///< 32FC1
  cv::Mat mask;   ///< 8UC1, 255 = valid floor
};

/// @brief Samples the floor square (odometry frame, axis aligned) centred at `center_odom`
/// with `cells` x `cells` cells of `resolution_m` from a view through the configured rig.
/// Cells outside the image, above the horizon or near / behind lidar obstacles are masked.
Orthophoto buildOrthophoto(const RefinerView& view, const core::CameraRig& rig,
                           const Eigen::Vector2d& center_odom, int cells, double resolution_m,
                           double obstacle_clearance_m);

/// @brief Normalized cross-correlation of a masked template over a masked search image
/// (only pixels valid in both count), coarse to fine: positions away from every local
/// maximum of a coarse pass, or with too little overlap, score -1.
cv::Mat maskedNcc(const Orthophoto& search, const Orthophoto& templ, double min_overlap);

/// @brief The refinement of one goal.
class GoalRefiner {
 public:
  GoalRefiner(core::CameraRig rig, RefinerConfig config = {});

  /// @brief Keeps the template from the clicked frame. Engages (returns true) only when the
  /// click is at least min_click_distance_m away and the template has enough valid floor.
  bool start(const RefinerView& clicked, const Eigen::Vector2d& goal_odom);
  /// @brief Forgets the goal.
  void stop();
  bool engaged() const { return engaged_; }
  /// @brief True when a refinement is due at this distance to the goal.
  bool due(double distance_m) const;
  /// @brief Matches the template in the view around `current_goal_odom`. Marks the
  /// distance step as done whatever the outcome; nullopt when the match is weak or ambiguous.
  std::optional<Refinement> refine(const RefinerView& view,
                                   const Eigen::Vector2d& current_goal_odom, double distance_m);
  /// @brief Successful refinements for the current goal.
  int refinements() const { return refinements_; }
  const RefinerConfig& config() const { return config_; }

 private:
  core::CameraRig rig_;
  RefinerConfig config_;
  bool engaged_ = false;
  Orthophoto template_;
  Eigen::Vector2d clicked_goal_ = Eigen::Vector2d::Zero();
  double next_distance_m_ = 0.0;
  int refinements_ = 0;
};

}  // namespace clickgo::nav
