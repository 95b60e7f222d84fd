#pragma once
/// @file local_grid.hpp
/// @brief A local occupancy grid in the odometry frame, filled from the recent scans, its
/// clearance field, a grid search from the robot to the goal, and the narrow passages (doors)
/// along the path found. Pure code: no MRPT, no clock; everything in metres, odometry frame.

#include <cstdint>
#include <optional>
#include <vector>

#include "clickgo/core/types.hpp"

namespace clickgo::nav {

/// @brief Occupancy from scans (hits raise a cell's score, beams passing through lower it) and
/// the distance from every cell to the nearest occupied cell (the clearance).
class LocalGrid {
 public:
  /// Covers the rectangle [min_m, max_m] with square cells (everything unknown = free).
  /// Non-finite or empty rectangles, or resolutions outside [0.01, 1] m, leave the grid empty.
  /// The number of cells is capped (the rectangle shrinks around its centre).
  void reset(const Eigen::Vector2d& min_m, const Eigen::Vector2d& max_m, double resolution_m);
  bool empty() const { return width_ == 0 || height_ == 0; }
  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_m_; }
  Eigen::Vector2d origin() const { return origin_m_; }
  bool contains(const Eigen::Vector2d& p) const;

  /// One scan: beams from `sensor_odom` to each point (odometry frame) free the cells on the
  /// way, the end cells are hit. Non-finite points are skipped; points outside the grid only
  /// free the cells inside it. `clear_only` (empty, or one flag per point): a flagged beam ends
  /// on something that moves (a person): it frees its cells up to and a little past its end
  /// (kClearPast cells, the person's body seen before) and marks nothing.
  void insertScan(const Eigen::Vector2d& sensor_odom, const std::vector<Eigen::Vector2d>& points,
                  const std::vector<bool>& clear_only = {});
  /// Marks the cells within radius_m of a point as occupied (tests, known obstacles).
  void markOccupied(const Eigen::Vector2d& p, double radius_m = 0.0);
  bool occupiedAt(const Eigen::Vector2d& p) const;

  /// Recomputes the clearance field (two-pass chamfer, metres, at most cap_m).
  void computeClearance(double cap_m = 2.0);
  /// Clearance at a point (0 outside the grid; cap when never computed or nothing is near).
  double clearanceAt(const Eigen::Vector2d& p) const;
  /// The occupied cell centre nearest to p within radius_m on the side `side` of p
  /// (side zero = any, else only cells q with (q - p) . side < -0.3 |q - p| |side|).
  std::optional<Eigen::Vector2d> nearestOccupied(const Eigen::Vector2d& p, double radius_m,
                                                 const Eigen::Vector2d& side) const;

  /// Extra cost (per metre travelled) on the cells within radius_m of a point; replanning then
  /// prefers another way (a recovery's "try the other side / another opening").
  void addPenalty(const Eigen::Vector2d& p, double radius_m, double cost);
  void clearPenalties();

  // ----- cells -----
  int index(int ix, int iy) const { return iy * width_ + ix; }
  bool cellOf(const Eigen::Vector2d& p, int& ix, int& iy) const;
  Eigen::Vector2d centre(int ix, int iy) const;
  bool occupied(int i) const { return score_[static_cast<std::size_t>(i)] >= kOccupied; }
  double clearance(int i) const { return clearance_m_[static_cast<std::size_t>(i)]; }
  float penalty(int i) const { return penalty_[static_cast<std::size_t>(i)]; }

  static constexpr int kMaxCells = 90000;
  static constexpr int kClearPast = 2;  ///< cells freed past the end of a clear_only beam

 private:
  static constexpr std::int8_t kHit = 4, kMiss = 1, kMax = 12, kMin = -4, kOccupied = 3;
  int width_ = 0, height_ = 0;
  double resolution_m_ = 0.05;
  Eigen::Vector2d origin_m_{0.0, 0.0};  // corner of cell (0, 0)
  std::vector<std::int8_t> score_;
  std::vector<float> clearance_m_;
  std::vector<float> penalty_;
  double cap_m_ = 2.0;
};

/// @brief How the grid search weighs a way.
struct PlanParams {
  double robot_half_width_m = 0.2;  ///< cells closer than this + margin to an obstacle are walls
  double margin_m = 0.04;
  double preferred_clearance_m = 0.6;  ///< closer than this costs extra (keeps to the middle)
  double proximity_weight = 3.0;       ///< extra cost per metre at zero clearance
  double start_escape_m = 0.35;        ///< around the start, blocked cells may be crossed
};

/// @brief A* from start to goal on the grid (8-connected); the path as cell centres from the
/// start to the goal, empty when there is none. The clearance field must be computed.
std::vector<Eigen::Vector2d> planPath(const LocalGrid& grid, const Eigen::Vector2d& start,
                                      const Eigen::Vector2d& goal, const PlanParams& params);

/// @brief A narrow passage (a door) on a path.
struct Passage {
  Eigen::Vector2d centre_m{0.0, 0.0};
  Eigen::Vector2d axis{1.0, 0.0};  ///< unit, across the opening, in the direction of travel
  double width_m = 0.0;            ///< jamb to jamb
  double along_path_m = 0.0;       ///< path length from the start to the passage
};

/// @brief The first place along the path (within max_along_m of its start) that has obstacles
/// on both sides closer than narrow_m: its centre between the two jambs, its axis and width.
std::optional<Passage> findPassage(const LocalGrid& grid, const std::vector<Eigen::Vector2d>& path,
                                   double narrow_m, double max_along_m);

/// @brief The widest gap (jamb to jamb) the path search would need when even a robot-sized
/// search finds no way: the grid searched again with a small inflation; nullopt when there is
/// no gap at all (a closed wall).
std::optional<Passage> findNarrowGap(const LocalGrid& grid, const Eigen::Vector2d& start,
                                     const Eigen::Vector2d& goal, const PlanParams& params);

}  // namespace clickgo::nav
