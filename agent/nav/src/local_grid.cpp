#include "clickgo/nav/local_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace clickgo::nav {

namespace {

bool finite(const Eigen::Vector2d& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y());
}

}  // namespace

void LocalGrid::reset(const Eigen::Vector2d& min_m, const Eigen::Vector2d& max_m,
                      double resolution_m) {
  width_ = height_ = 0;
  score_.clear();
  clearance_m_.clear();
  penalty_.clear();
  if (!finite(min_m) || !finite(max_m) || !std::isfinite(resolution_m) || resolution_m < 0.01 ||
      resolution_m > 1.0 || max_m.x() <= min_m.x() || max_m.y() <= min_m.y()) {
    return;
  }
  resolution_m_ = resolution_m;
  Eigen::Vector2d lo = min_m, hi = max_m;
  // Cap the number of cells: shrink the rectangle around its centre.
  const double cells = (hi.x() - lo.x()) * (hi.y() - lo.y()) / (resolution_m * resolution_m);
  if (cells > kMaxCells) {
    const double f = std::sqrt(kMaxCells / cells);
    const Eigen::Vector2d c = 0.5 * (lo + hi), half = 0.5 * (hi - lo) * f;
    lo = c - half;
    hi = c + half;
  }
  width_ = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / resolution_m)));
  height_ = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / resolution_m)));
  origin_m_ = lo;
  const auto n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  score_.assign(n, 0);
  clearance_m_.assign(n, static_cast<float>(cap_m_));
  penalty_.assign(n, 0.0f);
}

bool LocalGrid::cellOf(const Eigen::Vector2d& p, int& ix, int& iy) const {
  if (empty() || !finite(p))
    return false;
  const double fx = (p.x() - origin_m_.x()) / resolution_m_;
  const double fy = (p.y() - origin_m_.y()) / resolution_m_;
  if (fx < 0.0 || fy < 0.0 || fx >= width_ || fy >= height_)
    return false;
  ix = static_cast<int>(fx);
  iy = static_cast<int>(fy);
  return true;
}

bool LocalGrid::contains(const Eigen::Vector2d& p) const {
  int ix = 0, iy = 0;
  return cellOf(p, ix, iy);
}

Eigen::Vector2d LocalGrid::centre(int ix, int iy) const {
  return origin_m_ + resolution_m_ * Eigen::Vector2d(ix + 0.5, iy + 0.5);
}

void LocalGrid::insertScan(const Eigen::Vector2d& sensor_odom,
                           const std::vector<Eigen::Vector2d>& points,
                           const std::vector<bool>& clear_only) {
  if (empty() || !finite(sensor_odom))
    return;
  const bool flags = clear_only.size() == points.size();
  const Eigen::Vector2d s = (sensor_odom - origin_m_) / resolution_m_;
  for (std::size_t pi = 0; pi < points.size(); ++pi) {
    const Eigen::Vector2d& p = points[pi];
    if (!finite(p))
      continue;
    const bool person = flags && clear_only[pi];
    Eigen::Vector2d e = (p - origin_m_) / resolution_m_;
    double len = (e - s).norm();
    if (len > 4000.0)
      continue;
    if (person && len > 1e-6) {  // on through the end: the person's body, seen before
      e = s + (e - s) * ((len + kClearPast + 0.5) / len);
      len += kClearPast + 0.5;
    }
    // Free the cells along the beam (one-cell steps), short of the end cell (a person's beam:
    // to its end).
    const int ex = static_cast<int>(std::floor(e.x())), ey = static_cast<int>(std::floor(e.y()));
    const int steps = static_cast<int>(std::ceil(len));
    int last = -1;
    for (int k = 0; k <= steps; ++k) {
      const Eigen::Vector2d q = s + (e - s) * (static_cast<double>(k) / std::max(1, steps));
      const int ix = static_cast<int>(std::floor(q.x())), iy = static_cast<int>(std::floor(q.y()));
      if (ix < 0 || iy < 0 || ix >= width_ || iy >= height_)
        continue;
      if (!person && (k == steps || (std::abs(ix - ex) <= 1 && std::abs(iy - ey) <= 1)))
        break;
      const int i = index(ix, iy);
      if (i == last)
        continue;
      last = i;
      auto& c = score_[static_cast<std::size_t>(i)];
      c = static_cast<std::int8_t>(person ? std::min<int>(c, 0) : std::max<int>(kMin, c - kMiss));
    }
    if (!person && ex >= 0 && ey >= 0 && ex < width_ && ey < height_) {
      auto& c = score_[static_cast<std::size_t>(index(ex, ey))];
      c = static_cast<std::int8_t>(std::min<int>(kMax, c + kHit));
    }
  }
}

void LocalGrid::markOccupied(const Eigen::Vector2d& p, double radius_m) {
  if (empty() || !finite(p) || !std::isfinite(radius_m))
    return;
  const int r = static_cast<int>(std::ceil(std::max(0.0, radius_m) / resolution_m_));
  int cx = 0, cy = 0;
  const Eigen::Vector2d q = (p - origin_m_) / resolution_m_;
  cx = static_cast<int>(std::floor(q.x()));
  cy = static_cast<int>(std::floor(q.y()));
  for (int y = cy - r; y <= cy + r; ++y) {
    for (int x = cx - r; x <= cx + r; ++x) {
      if (x < 0 || y < 0 || x >= width_ || y >= height_)
        continue;
      if ((centre(x, y) - p).norm() <= std::max(radius_m, 0.5 * resolution_m_))
        score_[static_cast<std::size_t>(index(x, y))] = kMax;
    }
  }
}

bool LocalGrid::occupiedAt(const Eigen::Vector2d& p) const {
  int ix = 0, iy = 0;
  return cellOf(p, ix, iy) && occupied(index(ix, iy));
}

void LocalGrid::computeClearance(double cap_m) {
  if (empty())
    return;
  cap_m_ = std::isfinite(cap_m) && cap_m > 0.0 ? cap_m : 2.0;
  const float inf = std::numeric_limits<float>::max() / 4;
  std::vector<float>& d = clearance_m_;
  for (std::size_t i = 0; i < d.size(); ++i)
    d[i] = score_[i] >= kOccupied ? 0.0f : inf;
  const float a = 1.0f, b = 1.41421356f;
  auto relax = [&](int x, int y, int nx, int ny, float w) {
    if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_)
      return;
    float& here = d[static_cast<std::size_t>(index(x, y))];
    here = std::min(here, d[static_cast<std::size_t>(index(nx, ny))] + w);
  };
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      relax(x, y, x - 1, y, a);
      relax(x, y, x - 1, y - 1, b);
      relax(x, y, x, y - 1, a);
      relax(x, y, x + 1, y - 1, b);
    }
  }
  for (int y = height_ - 1; y >= 0; --y) {
    for (int x = width_ - 1; x >= 0; --x) {
      relax(x, y, x + 1, y, a);
      relax(x, y, x + 1, y + 1, b);
      relax(x, y, x, y + 1, a);
      relax(x, y, x - 1, y + 1, b);
    }
  }
  const auto cap = static_cast<float>(cap_m_);
  for (float& v : d)
    v = std::min(cap, v * static_cast<float>(resolution_m_));
}

double LocalGrid::clearanceAt(const Eigen::Vector2d& p) const {
  int ix = 0, iy = 0;
  if (!cellOf(p, ix, iy))
    return 0.0;
  return clearance(index(ix, iy));
}

std::optional<Eigen::Vector2d> LocalGrid::nearestOccupied(const Eigen::Vector2d& p, double radius_m,
                                                          const Eigen::Vector2d& side) const {
  if (empty() || !finite(p) || !std::isfinite(radius_m) || radius_m <= 0.0 || !finite(side))
    return std::nullopt;
  const int r = std::min(400, static_cast<int>(std::ceil(radius_m / resolution_m_)) + 1);
  const Eigen::Vector2d q = (p - origin_m_) / resolution_m_;
  const int cx = static_cast<int>(std::floor(q.x())), cy = static_cast<int>(std::floor(q.y()));
  const double side_norm = side.norm();
  std::optional<Eigen::Vector2d> best;
  double best_d = radius_m;
  for (int y = std::max(0, cy - r); y <= std::min(height_ - 1, cy + r); ++y) {
    for (int x = std::max(0, cx - r); x <= std::min(width_ - 1, cx + r); ++x) {
      if (!occupied(index(x, y)))
        continue;
      const Eigen::Vector2d c = centre(x, y);
      const double dist = (c - p).norm();
      if (dist > best_d)
        continue;
      if (side_norm > 0.0 && (c - p).dot(side) >= -0.3 * dist * side_norm)
        continue;
      best_d = dist;
      best = c;
    }
  }
  return best;
}

void LocalGrid::addPenalty(const Eigen::Vector2d& p, double radius_m, double cost) {
  if (empty() || !finite(p) || !std::isfinite(radius_m) || !std::isfinite(cost))
    return;
  const int r = std::min(400, static_cast<int>(std::ceil(std::max(0.0, radius_m) / resolution_m_)));
  const Eigen::Vector2d q = (p - origin_m_) / resolution_m_;
  const int cx = static_cast<int>(std::floor(q.x())), cy = static_cast<int>(std::floor(q.y()));
  for (int y = std::max(0, cy - r); y <= std::min(height_ - 1, cy + r); ++y) {
    for (int x = std::max(0, cx - r); x <= std::min(width_ - 1, cx + r); ++x) {
      if ((centre(x, y) - p).norm() <= radius_m) {
        auto& v = penalty_[static_cast<std::size_t>(index(x, y))];
        v = std::min(1e6f, v + static_cast<float>(std::max(0.0, cost)));
      }
    }
  }
}

void LocalGrid::clearPenalties() {
  std::fill(penalty_.begin(), penalty_.end(), 0.0f);
}

std::vector<Eigen::Vector2d> planPath(const LocalGrid& grid, const Eigen::Vector2d& start,
                                      const Eigen::Vector2d& goal, const PlanParams& params) {
  std::vector<Eigen::Vector2d> path;
  int sx = 0, sy = 0, gx = 0, gy = 0;
  if (!grid.cellOf(start, sx, sy) || !grid.cellOf(goal, gx, gy))
    return path;
  const int w = grid.width(), h = grid.height();
  const double res = grid.resolution();
  const double wall = params.robot_half_width_m + params.margin_m;
  const double pref = std::max(params.preferred_clearance_m, 1e-3);
  const auto n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  std::vector<float> g(n, std::numeric_limits<float>::infinity());
  std::vector<int> parent(n, -1);
  std::vector<std::uint8_t> closed(n, 0);
  auto passable = [&](int x, int y) {
    const int i = grid.index(x, y);
    if (grid.occupied(i))
      return false;
    if (grid.clearance(i) >= wall)
      return true;
    const Eigen::Vector2d c = grid.centre(x, y);
    return (c - start).norm() <= params.start_escape_m || (c - goal).norm() <= 0.15;
  };
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const int s = grid.index(sx, sy), t = grid.index(gx, gy);
  auto heuristic = [&](int x, int y) {
    return static_cast<float>(std::hypot(x - gx, y - gy) * res);
  };
  g[static_cast<std::size_t>(s)] = 0.0f;
  open.push({heuristic(sx, sy), s});
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  bool found = false;
  while (!open.empty()) {
    const int i = open.top().second;
    open.pop();
    if (closed[static_cast<std::size_t>(i)])
      continue;
    closed[static_cast<std::size_t>(i)] = 1;
    if (i == t) {
      found = true;
      break;
    }
    const int x = i % w, y = i / w;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + kDx[k], ny = y + kDy[k];
      if (nx < 0 || ny < 0 || nx >= w || ny >= h)
        continue;
      const int j = grid.index(nx, ny);
      if (closed[static_cast<std::size_t>(j)] || !passable(nx, ny))
        continue;
      const double len = (k < 4 ? 1.0 : 1.41421356) * res;
      const double prox = std::max(0.0, pref - grid.clearance(j)) / pref;
      const double cost = len * (1.0 + params.proximity_weight * prox * prox + grid.penalty(j));
      const float ng = g[static_cast<std::size_t>(i)] + static_cast<float>(cost);
      if (ng < g[static_cast<std::size_t>(j)]) {
        g[static_cast<std::size_t>(j)] = ng;
        parent[static_cast<std::size_t>(j)] = i;
        open.push({ng + heuristic(nx, ny), j});
      }
    }
  }
  if (!found)
    return path;
  for (int i = t; i >= 0; i = parent[static_cast<std::size_t>(i)])
    path.push_back(grid.centre(i % w, i / w));
  std::reverse(path.begin(), path.end());
  return path;
}

std::optional<Passage> findPassage(const LocalGrid& grid, const std::vector<Eigen::Vector2d>& path,
                                   double narrow_m, double max_along_m) {
  if (path.size() < 3 || !std::isfinite(narrow_m) || std::isnan(max_along_m))
    return std::nullopt;
  double along = 0.0;
  std::size_t i = 1;
  while (i + 1 < path.size()) {
    along += (path[i] - path[i - 1]).norm();
    if (along > max_along_m)
      return std::nullopt;
    if (grid.clearanceAt(path[i]) >= narrow_m) {
      ++i;
      continue;
    }
    // A narrow stretch: its narrowest point with obstacles on both sides. A stretch can begin
    // beside one wall only (the robot next to the wall, before an angled door) and lead into
    // the door: its narrowest point beside that wall is no passage, the door further on is.
    std::vector<std::pair<std::size_t, double>> stretch;  // index, path length to it
    std::size_t j = i;
    double a = along;
    while (j + 1 < path.size() && grid.clearanceAt(path[j]) < narrow_m) {
      stretch.emplace_back(j, a);
      ++j;
      a += (path[j] - path[j - 1]).norm();
    }
    std::stable_sort(stretch.begin(), stretch.end(), [&](const auto& l, const auto& r) {
      return grid.clearanceAt(path[l.first]) < grid.clearanceAt(path[r.first]);
    });
    const double res = grid.resolution();
    for (const auto& [best, best_along] : stretch) {
      const Eigen::Vector2d p = path[best];
      const double c = grid.clearanceAt(p);
      const auto o1 = grid.nearestOccupied(p, c + 2.0 * res, Eigen::Vector2d::Zero());
      const auto o2 = o1 ? grid.nearestOccupied(p, narrow_m + 2.0 * res, *o1 - p) : std::nullopt;
      if (!o1 || !o2)
        continue;
      Passage out;
      out.centre_m = 0.5 * (*o1 + *o2);
      const Eigen::Vector2d u = (*o2 - *o1).normalized();
      Eigen::Vector2d axis(-u.y(), u.x());
      const std::size_t lo = best >= 3 ? best - 3 : 0;
      const std::size_t hi = std::min(path.size() - 1, best + 3);
      if (axis.dot(path[hi] - path[lo]) < 0.0)
        axis = -axis;
      out.axis = axis;
      out.width_m = std::max(0.0, (*o2 - *o1).norm() - res);
      out.along_path_m = best_along;
      return out;
    }
    i = j + 1;
    along = a;
  }
  return std::nullopt;
}

std::optional<Passage> findNarrowGap(const LocalGrid& grid, const Eigen::Vector2d& start,
                                     const Eigen::Vector2d& goal, const PlanParams& params) {
  PlanParams thin = params;
  thin.robot_half_width_m = 0.5 * grid.resolution();
  thin.margin_m = 0.0;
  const auto path = planPath(grid, start, goal, thin);
  if (path.empty())
    return std::nullopt;
  return findPassage(grid, path, params.robot_half_width_m + params.margin_m,
                     std::numeric_limits<double>::infinity());
}

}  // namespace clickgo::nav
