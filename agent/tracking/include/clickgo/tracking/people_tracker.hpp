#pragma once
/// @file people_tracker.hpp
/// @brief Moving obstacles (people) found in lidar scans, followed over time in the odometry
/// frame with a velocity, and predicted ahead.
///
/// Each scan is cut into clusters (returns of consecutive beams closer than cluster_gap_m); a
/// cluster of person size (a body or a pair of legs: at most max_width_m across) that stands
/// in front of what is beside it (the neighbouring beams have no return or one at least
/// depth_jump_m farther: a sparsely sampled piece of wall does not) and is not straight (a
/// piece of wall seen at a grazing angle is; a body is round) is matched to the
/// nearest track within gate_m of where that track should be now, or starts a new one. A track
/// follows its cluster's centre with an alpha-beta filter. It counts as **moving** once it has
/// been seen in confirm_scans scans, has a filtered speed above moving_speed_mps and has
/// moved at least min_travel_m from where it was first seen: static things (a chair leg, the
/// end of a wall whose visible part changes as the robot drives) do not travel that far, so
/// they never become moving; nor does a cluster lying mostly on cells that have had returns
/// for static_span_s (something standing there). Walls and large objects (wider clusters) are not
/// tracked; they are static obstacles as before.
///
/// predicted() gives the moving tracks (and those that moved within recent_moving_s) as
/// discs with a velocity in the robot's base frame: the safety governor keeps every command
/// out of where they will be (it slows, stops short of a crossing line, and goes on once the
/// person has passed). personBeams() tells the passage grid which returns are people.
///
/// Pure: no threads, no clock of its own (stamps come with the scans). Never throws on bad
/// input (non-finite scans or poses are ignored).

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "clickgo/agent/robot_driver.hpp"
#include "clickgo/core/types.hpp"

namespace clickgo::tracking {

struct TrackerConfig {
  double cluster_gap_m = 0.15;     ///< consecutive returns closer than this: one cluster
  int min_cluster_points = 2;      ///< fewer returns: noise
  double max_width_m = 0.9;        ///< wider clusters are walls or furniture (not tracked)
  double depth_jump_m = 0.3;       ///< a cluster's neighbouring beams are this much farther
  double line_min_length_m = 0.2;  ///< a cluster at least this long ...
  double line_tolerance_m = 0.04;  ///< ... with every point this near its chord is a wall
  double gate_m = 0.6;             ///< a cluster this far from a track's prediction is new
  double alpha = 0.5;              ///< position gain of the alpha-beta filter
  double beta = 0.2;               ///< velocity gain
  double max_speed_mps = 2.5;      ///< faster estimates are clamped (people walk < 2 m/s)
  int confirm_scans = 3;           ///< scans a track must be seen in before it can move
  double moving_speed_mps = 0.15;  ///< filtered speed above this ...
  double min_travel_m = 0.25;      ///< ... and this far from where it was first seen
  double forget_s = 0.6;           ///< a track unseen for this long is dropped
  /// Static memory: an odometry-frame cell with returns for static_span_s, never more than
  /// static_gap_s apart, holds something that stands there; a cluster with more than
  /// max_static_fraction of its returns on such cells is not moving (a piece of wall whose
  /// visible part slides as the robot drives by; a walking person reaches new cells).
  double static_cell_m = 0.1;
  double static_span_s = 2.0;
  double static_gap_s = 0.5;
  double max_static_fraction = 0.5;
  double person_radius_m = 0.25;  ///< smallest disc a person is predicted as
  /// A track that stopped moving less than this long ago still counts as a person: for
  /// predicted() (at its current velocity: someone who stopped, or stands pressed against the
  /// robot) and personBeams() (a person who stops in a doorway is not a wall).
  double recent_moving_s = 3.0;
};

struct Track {
  std::uint32_t id = 0;
  Eigen::Vector2d position_m{0.0, 0.0};  ///< odometry frame, at last_seen_s
  Eigen::Vector2d velocity_mps{0.0, 0.0};
  Eigen::Vector2d first_position_m{0.0, 0.0};
  double radius_m = 0.0;  ///< half the cluster's extent
  double first_seen_s = 0.0;
  double last_seen_s = 0.0;
  int hits = 0;  ///< scans it was seen in
  bool moving = false;
  double last_moving_s = -1.0;  ///< last scan stamp at which it was moving (-1: never)
  /// Beams of its cluster in the last scan it was seen in (first to last, in scan order; a
  /// cluster across the end of a full-circle scan has first_beam > last_beam).
  std::size_t first_beam = 0, last_beam = 0;
};

class PeopleTracker {
 public:
  explicit PeopleTracker(TrackerConfig config = {});

  /// @brief One scan, with the robot's pose (odometry frame) at the scan's stamp.
  void update(const agent::LidarScan& scan, const core::Pose2D& robot_odom);
  /// @brief Forgets every track (new trial, relocalised).
  void reset();

  const std::vector<Track>& tracks() const { return tracks_; }
  /// @brief The tracks that are moving.
  std::vector<Track> movingTracks() const;
  /// @brief Every track moving now or within recent_moving_s (extrapolated to now_s), in
  /// the robot base frame at robot_odom_now: position, velocity, radius (at least
  /// person_radius_m).
  struct Predicted {
    Eigen::Vector2d position_m;
    Eigen::Vector2d velocity_mps;
    double radius_m = 0.0;
  };
  std::vector<Predicted> predicted(const core::Pose2D& robot_odom_now, double now_s) const;
  /// @brief Which beams of the last scan given to update() (stamped `stamp_s`) hit a person:
  /// the clusters of tracks that are moving or were moving within recent_moving_s. One flag
  /// per beam of that scan; empty when `stamp_s` is not that scan's stamp (or nobody moves).
  /// An occupancy grid can clear along these beams without marking their ends, so that a
  /// person in a doorway is not taken for a wall.
  std::vector<bool> personBeams(double stamp_s) const;
  const TrackerConfig& config() const { return config_; }

 private:
  struct Cluster {
    Eigen::Vector2d centre_m;
    double radius_m = 0.0;
    double static_fraction = 0.0;  ///< of its returns on cells that have been occupied a while
    std::size_t first_beam = 0, last_beam = 0;
  };
  struct Cell {
    double first_s = -1.0;  ///< start of the current stay (returns at most static_gap_s apart)
    double last_s = -1.0;
  };
  std::vector<Cluster> clusters(const agent::LidarScan& scan, const core::Pose2D& robot_odom,
                                std::vector<Eigen::Vector2d>* points_odom) const;
  std::int64_t cellKey(const Eigen::Vector2d& p) const;
  bool isStatic(const Eigen::Vector2d& p, double t_s) const;
  void remember(const std::vector<Eigen::Vector2d>& points_odom, double t_s);

  TrackerConfig config_;
  std::vector<Track> tracks_;
  std::unordered_map<std::int64_t, Cell> cells_;  ///< odometry-frame cells with returns
  std::uint32_t next_id_ = 1;
  double last_stamp_s_ = -1.0;
  std::size_t last_beam_count_ = 0;  ///< beams of the last scan
};

}  // namespace clickgo::tracking
