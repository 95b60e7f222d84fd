#include "clickgo/tracking/people_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <unordered_map>

namespace clickgo::tracking {

namespace {

bool finitePose(const core::Pose2D& p) {
  return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.yaw_rad);
}

/// A piece of a wall: long enough to tell, and every point near the chord from its first to
/// its last point. People are round (a body's arc bulges from its chord by several cm).
template <class Hits>
bool lineLike(const Hits& g, const TrackerConfig& c) {
  const Eigen::Vector2d a = g.front().p, b = g.back().p;
  const double chord = (b - a).norm();
  if (chord < c.line_min_length_m)
    return false;
  const Eigen::Vector2d n = Eigen::Vector2d(a.y() - b.y(), b.x() - a.x()) / chord;
  double bulge = 0.0;
  for (const auto& h : g)
    bulge = std::max(bulge, std::abs((h.p - a).dot(n)));
  return bulge < c.line_tolerance_m;
}

}  // namespace

PeopleTracker::PeopleTracker(TrackerConfig config) : config_(config) {}

void PeopleTracker::reset() {
  tracks_.clear();
  cells_.clear();
  last_stamp_s_ = -1.0;
  last_beam_count_ = 0;
}

std::vector<PeopleTracker::Cluster> PeopleTracker::clusters(
    const agent::LidarScan& scan, const core::Pose2D& robot_odom,
    std::vector<Eigen::Vector2d>* points_odom) const {
  // Returns in the odometry frame, in beam order, with their beam index.
  const core::Pose2D sensor = core::compose(robot_odom, scan.sensor_pose);
  const std::size_t n = scan.ranges_m.size();
  struct Hit {
    std::size_t beam;
    Eigen::Vector2d p;
  };
  std::vector<Hit> hits;
  hits.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!scan.isReturn(i))
      continue;
    const double r = scan.ranges_m[i];
    const double a = scan.angle_rad(i);
    hits.push_back({i, core::transformPoint(sensor, {r * std::cos(a), r * std::sin(a)})});
  }
  std::vector<std::vector<Hit>> groups;
  for (const Hit& h : hits) {
    if (groups.empty() || h.beam != groups.back().back().beam + 1 ||
        (h.p - groups.back().back().p).norm() > config_.cluster_gap_m) {
      groups.emplace_back();
    }
    groups.back().push_back(h);
  }
  // A full circle: the last group may continue the first one.
  const bool full_circle = std::abs(scan.angle_increment_rad * static_cast<double>(n) -
                                    2.0 * M_PI) < 2.0 * std::abs(scan.angle_increment_rad);
  if (full_circle && groups.size() > 1 && groups.front().front().beam == 0 &&
      groups.back().back().beam == n - 1 &&
      (groups.front().front().p - groups.back().back().p).norm() <= config_.cluster_gap_m) {
    groups.front().insert(groups.front().begin(), groups.back().begin(), groups.back().end());
    groups.pop_back();
  }
  // A separate object stands in front of what is beside it: each neighbouring beam has no
  // return or one clearly farther. A part of a wall sampled sparsely (far or at a grazing
  // angle) has neighbours at about its own range and is not an object.
  auto beside = [&](std::size_t beam, long step) -> std::size_t {
    const long m = static_cast<long>(n);
    long j = static_cast<long>(beam) + step;
    if (full_circle)
      j = ((j % m) + m) % m;
    return (j < 0 || j >= m) ? n : static_cast<std::size_t>(j);
  };
  auto clearSide = [&](std::size_t j, double nearest_m) {
    if (j >= n || !scan.isReturn(j))
      return true;
    return scan.ranges_m[j] > nearest_m + config_.depth_jump_m;
  };
  std::vector<Cluster> out;
  for (const auto& g : groups) {
    if (static_cast<int>(g.size()) < config_.min_cluster_points)
      continue;
    Eigen::Vector2d lo = g.front().p, hi = g.front().p;
    double nearest_m = std::numeric_limits<double>::infinity();
    for (const auto& h : g) {
      lo = lo.cwiseMin(h.p);
      hi = hi.cwiseMax(h.p);
      nearest_m = std::min(nearest_m, static_cast<double>(scan.ranges_m[h.beam]));
    }
    const double width = (hi - lo).norm();
    if (width > config_.max_width_m || lineLike(g, config_))
      continue;
    if (!clearSide(beside(g.front().beam, -1), nearest_m) ||
        !clearSide(beside(g.back().beam, +1), nearest_m)) {
      continue;
    }
    std::size_t on_static = 0;
    for (const auto& h : g)
      on_static += isStatic(h.p, scan.stamp_s) ? 1 : 0;
    out.push_back({0.5 * (lo + hi), 0.5 * width,
                   static_cast<double>(on_static) / static_cast<double>(g.size()), g.front().beam,
                   g.back().beam});
  }
  points_odom->clear();
  for (const Hit& h : hits)
    points_odom->push_back(h.p);
  return out;
}

std::int64_t PeopleTracker::cellKey(const Eigen::Vector2d& p) const {
  const double c = std::max(config_.static_cell_m, 1e-3);
  const auto ix = static_cast<std::int64_t>(std::floor(p.x() / c));
  const auto iy = static_cast<std::int64_t>(std::floor(p.y() / c));
  return (ix << 32) ^ (iy & 0xffffffffLL);
}

bool PeopleTracker::isStatic(const Eigen::Vector2d& p, double t_s) const {
  const auto it = cells_.find(cellKey(p));
  return it != cells_.end() && t_s - it->second.last_s <= config_.static_gap_s &&
         it->second.last_s - it->second.first_s >= config_.static_span_s;
}

void PeopleTracker::remember(const std::vector<Eigen::Vector2d>& points_odom, double t_s) {
  for (const auto& p : points_odom) {
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1e6)
      continue;
    Cell& c = cells_[cellKey(p)];
    if (c.last_s < 0.0 || t_s - c.last_s > config_.static_gap_s)
      c.first_s = t_s;  // seen again after a gap: a new stay
    c.last_s = t_s;
  }
  for (auto it = cells_.begin(); it != cells_.end();) {
    if (t_s - it->second.last_s > config_.static_gap_s)
      it = cells_.erase(it);
    else
      ++it;
  }
}

void PeopleTracker::update(const agent::LidarScan& scan, const core::Pose2D& robot_odom) {
  if (!std::isfinite(scan.stamp_s) || !finitePose(robot_odom) || scan.ranges_m.empty() ||
      !std::isfinite(scan.angle_min_rad) || !std::isfinite(scan.angle_increment_rad) ||
      scan.angle_increment_rad == 0.0) {
    return;
  }
  const double t = scan.stamp_s;
  if (last_stamp_s_ >= 0.0 && t <= last_stamp_s_)
    return;  // old or repeated scan
  last_stamp_s_ = t;
  last_beam_count_ = scan.ranges_m.size();
  std::vector<Eigen::Vector2d> points_odom;
  const std::vector<Cluster> found = clusters(scan, robot_odom, &points_odom);
  remember(points_odom, t);

  // Greedy nearest matching of clusters to the tracks' predictions, within the gate.
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t ti = 0; ti < tracks_.size(); ++ti) {
    const Track& tr = tracks_[ti];
    const Eigen::Vector2d predicted = tr.position_m + tr.velocity_mps * (t - tr.last_seen_s);
    for (std::size_t ci = 0; ci < found.size(); ++ci) {
      const double d = (found[ci].centre_m - predicted).norm();
      if (d <= config_.gate_m)
        pairs.emplace_back(d, ti, ci);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> track_used(tracks_.size(), false), cluster_used(found.size(), false);
  for (const auto& [d, ti, ci] : pairs) {
    if (track_used[ti] || cluster_used[ci])
      continue;
    track_used[ti] = cluster_used[ci] = true;
    Track& tr = tracks_[ti];
    const double dt = std::max(t - tr.last_seen_s, 1e-3);
    const Eigen::Vector2d& z = found[ci].centre_m;
    if (tr.hits == 1) {
      tr.velocity_mps = (z - tr.position_m) / dt;  // two-point start
      tr.position_m = z;
    } else {
      const Eigen::Vector2d predicted = tr.position_m + tr.velocity_mps * dt;
      const Eigen::Vector2d residual = z - predicted;
      tr.position_m = predicted + config_.alpha * residual;
      tr.velocity_mps += (config_.beta / dt) * residual;
    }
    const double speed = tr.velocity_mps.norm();
    if (speed > config_.max_speed_mps)
      tr.velocity_mps *= config_.max_speed_mps / speed;
    tr.radius_m = 0.7 * tr.radius_m + 0.3 * found[ci].radius_m;
    tr.last_seen_s = t;
    tr.first_beam = found[ci].first_beam;
    tr.last_beam = found[ci].last_beam;
    ++tr.hits;
    const double v = tr.velocity_mps.norm();
    const bool travelled = (tr.position_m - tr.first_position_m).norm() >= config_.min_travel_m;
    if (found[ci].static_fraction > config_.max_static_fraction) {
      tr.moving = false;  // on what has stood there for a while: a wall, furniture
    } else if (tr.moving) {
      tr.moving = v > 0.5 * config_.moving_speed_mps;
    } else {
      tr.moving = tr.hits >= config_.confirm_scans && v > config_.moving_speed_mps && travelled;
    }
    if (tr.moving)
      tr.last_moving_s = t;
  }
  // Tracks not seen for too long go; unmatched clusters start tracks.
  std::vector<Track> kept;
  kept.reserve(tracks_.size() + found.size());
  for (std::size_t ti = 0; ti < tracks_.size(); ++ti) {
    if (t - tracks_[ti].last_seen_s <= config_.forget_s)
      kept.push_back(tracks_[ti]);
  }
  for (std::size_t ci = 0; ci < found.size(); ++ci) {
    if (cluster_used[ci])
      continue;
    Track tr;
    tr.id = next_id_++;
    tr.position_m = tr.first_position_m = found[ci].centre_m;
    tr.radius_m = found[ci].radius_m;
    tr.first_seen_s = tr.last_seen_s = t;
    tr.first_beam = found[ci].first_beam;
    tr.last_beam = found[ci].last_beam;
    tr.hits = 1;
    kept.push_back(tr);
  }
  tracks_ = std::move(kept);
}

std::vector<Track> PeopleTracker::movingTracks() const {
  std::vector<Track> out;
  for (const Track& tr : tracks_) {
    if (tr.moving)
      out.push_back(tr);
  }
  return out;
}

std::vector<bool> PeopleTracker::personBeams(double stamp_s) const {
  std::vector<bool> out;
  if (!std::isfinite(stamp_s) || last_stamp_s_ < 0.0 || stamp_s != last_stamp_s_ ||
      last_beam_count_ == 0) {
    return out;
  }
  const std::size_t n = last_beam_count_;
  for (const Track& tr : tracks_) {
    if (tr.last_seen_s != stamp_s || tr.last_moving_s < 0.0 ||
        stamp_s - tr.last_moving_s > config_.recent_moving_s || tr.first_beam >= n ||
        tr.last_beam >= n) {
      continue;
    }
    if (out.empty())
      out.assign(n, false);
    // In scan order from first to last beam; across the end of a full circle when first > last.
    for (std::size_t i = tr.first_beam, k = 0; k < n; ++k, i = (i + 1) % n) {
      out[i] = true;
      if (i == tr.last_beam)
        break;
    }
  }
  return out;
}

std::vector<PeopleTracker::Predicted> PeopleTracker::predicted(const core::Pose2D& robot_odom_now,
                                                               double now_s) const {
  std::vector<Predicted> out;
  if (!finitePose(robot_odom_now) || !std::isfinite(now_s))
    return out;
  const core::Pose2D to_base = core::inverse(robot_odom_now);
  const double c = std::cos(to_base.yaw_rad), s = std::sin(to_base.yaw_rad);
  for (const Track& tr : tracks_) {
    if (!tr.moving &&
        (tr.last_moving_s < 0.0 || now_s - tr.last_moving_s > config_.recent_moving_s))
      continue;
    const double since_s = std::max(0.0, now_s - tr.last_seen_s);
    Predicted p;
    p.position_m = core::transformPoint(to_base, tr.position_m + tr.velocity_mps * since_s);
    p.velocity_mps = {c * tr.velocity_mps.x() - s * tr.velocity_mps.y(),
                      s * tr.velocity_mps.x() + c * tr.velocity_mps.y()};
    p.radius_m = std::max(tr.radius_m, config_.person_radius_m);
    out.push_back(p);
  }
  return out;
}

}  // namespace clickgo::tracking
