#include "clickgo/core/projection.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace clickgo::core {
namespace {

struct CodeEntry {
  Refusal refusal;
  std::string_view code;
  std::string_view message;
};

constexpr std::array<CodeEntry, 8> kCodes{{
    {Refusal::none, "ok", "OK"},
    {Refusal::outside_image, "outside_image",
     "That point is outside the picture \xE2\x80\x94 click inside the video"},
    {Refusal::above_horizon, "above_horizon",
     "That point is above the horizon \xE2\x80\x94 click on the floor"},
    {Refusal::beyond_range, "beyond_range", "Too far \xE2\x80\x94 click closer to the robot"},
    {Refusal::behind_camera, "behind_camera", "That point is behind the camera"},
    {Refusal::on_obstacle, "on_obstacle",
     "Something is in the way \xE2\x80\x94 click on free floor"},
    {Refusal::stale_frame, "stale_frame",
     "The video is too old \xE2\x80\x94 wait for a fresh picture and click again"},
    {Refusal::unreachable, "unreachable", "The robot cannot find a way there"},
}};

}  // namespace

std::string_view refusalCode(Refusal r) {
  for (const auto& e : kCodes) {
    if (e.refusal == r) {
      return e.code;
    }
  }
  return "unknown";
}

std::string_view refusalMessage(Refusal r) {
  for (const auto& e : kCodes) {
    if (e.refusal == r) {
      return e.message;
    }
  }
  return "Unknown refusal";
}

std::string refusalMessage(Refusal r, double max_range_m) {
  if (r == Refusal::beyond_range && std::isfinite(max_range_m)) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "Too far: clicks must be within %.1f m of the robot",
                  max_range_m);
    return buf;
  }
  return std::string(refusalMessage(r));
}

std::optional<Refusal> refusalFromCode(std::string_view code) {
  for (const auto& e : kCodes) {
    if (e.code == code) {
      return e.refusal;
    }
  }
  return std::nullopt;
}

Projector::Projector(const CameraModel& camera, const Eigen::Isometry3d& base_T_optical,
                     double max_range_m)
    : camera_(camera),
      base_T_optical_(base_T_optical),
      optical_T_base_(base_T_optical.inverse()),
      max_range_m_(max_range_m) {}

FloorHit Projector::pixelToFloor(const Pixel& p) const {
  FloorHit hit;
  if (!camera_.contains(p)) {
    hit.refusal = Refusal::outside_image;
    return hit;
  }
  const auto n = camera_.pixelToNormalized(p);
  if (!n) {  // outside the region the calibration can invert
    hit.refusal = Refusal::outside_image;
    return hit;
  }
  const Eigen::Vector3d ray = base_T_optical_.linear() * Eigen::Vector3d(n->x(), n->y(), 1.0);
  const Eigen::Vector3d& origin = base_T_optical_.translation();
  constexpr double kEps = 1e-9;
  if (!(ray.z() < -kEps * ray.norm())) {
    hit.refusal = Refusal::above_horizon;
    return hit;
  }
  const double s = -origin.z() / ray.z();
  if (!(s > 0.0)) {  // the camera is at or below the floor: the hit is behind it
    hit.refusal = Refusal::above_horizon;
    return hit;
  }
  hit.point_m = Eigen::Vector2d(origin.x() + s * ray.x(), origin.y() + s * ray.y());
  if (!(hit.point_m.norm() <= max_range_m_)) {
    hit.refusal = Refusal::beyond_range;
  }
  return hit;
}

PixelHit Projector::floorToPixel(const Eigen::Vector2d& floor_m) const {
  PixelHit hit;
  const Eigen::Vector3d q = optical_T_base_ * Eigen::Vector3d(floor_m.x(), floor_m.y(), 0.0);
  if (!(q.z() > 1e-9)) {
    hit.refusal = Refusal::behind_camera;
    return hit;
  }
  const Eigen::Vector2d n(q.x() / q.z(), q.y() / q.z());
  hit.pixel = camera_.normalizedToPixel(n);
  if (!camera_.inValidRegion(n) || !camera_.contains(hit.pixel)) {
    hit.refusal = Refusal::outside_image;
  }
  return hit;
}

PixelPolylines Projector::projectFloorPolyline(const Polygon2D& floor_m, bool closed) const {
  PixelPolylines pieces;
  const size_t n_vertices = floor_m.size();
  if (n_vertices < 2) {
    return pieces;
  }
  // A floor point is drawn when it is in front of the near plane, where the lens model is
  // valid, and inside the image.
  auto visible = [this](const Eigen::Vector2d& f, Pixel& out) {
    const Eigen::Vector3d q = optical_T_base_ * Eigen::Vector3d(f.x(), f.y(), 0.0);
    if (!(q.z() > kNearPlaneM)) {
      return false;
    }
    const Eigen::Vector2d n(q.x() / q.z(), q.y() / q.z());
    if (!camera_.inValidRegion(n)) {
      return false;
    }
    out = camera_.normalizedToPixel(n);
    return camera_.contains(out);
  };
  // Last visible point between a visible floor point a and an invisible one b.
  auto boundary = [&visible](Eigen::Vector2d a, Eigen::Vector2d b) {
    Pixel best;
    visible(a, best);
    for (int i = 0; i < 30; ++i) {
      const Eigen::Vector2d mid = 0.5 * (a + b);
      Pixel p;
      if (visible(mid, p)) {
        a = mid;
        best = p;
      } else {
        b = mid;
      }
    }
    return best;
  };

  std::vector<Pixel> current;
  bool prev_visible = false;
  Eigen::Vector2d prev_point = floor_m[0];
  bool first_visible = false;
  const size_t n_edges = closed ? n_vertices : n_vertices - 1;
  constexpr size_t kMaxSamplesPerEdge = 4000;
  for (size_t e = 0; e < n_edges; ++e) {
    const Eigen::Vector2d a = floor_m[e];
    const Eigen::Vector2d b = floor_m[(e + 1) % n_vertices];
    if (!a.allFinite() || !b.allFinite()) {
      if (!current.empty()) {
        pieces.push_back(std::move(current));
        current.clear();
      }
      prev_visible = false;
      continue;
    }
    const double len = (b - a).norm();
    const size_t steps = std::clamp<size_t>(static_cast<size_t>(std::ceil(len / kDensifyStepM)), 1,
                                            kMaxSamplesPerEdge);
    for (size_t k = (e == 0 ? 0 : 1); k <= steps; ++k) {
      const double t = static_cast<double>(k) / static_cast<double>(steps);
      const Eigen::Vector2d f = a + t * (b - a);
      Pixel p;
      const bool vis = visible(f, p);
      if (e == 0 && k == 0) {
        first_visible = vis;
        if (vis) {
          current.push_back(p);
        }
      } else if (vis && prev_visible) {
        current.push_back(p);
      } else if (vis && !prev_visible) {
        current.push_back(boundary(f, prev_point));
        current.push_back(p);
      } else if (!vis && prev_visible) {
        current.push_back(boundary(prev_point, f));
        pieces.push_back(std::move(current));
        current.clear();
      }
      prev_visible = vis;
      prev_point = f;
    }
  }
  if (!current.empty()) {
    pieces.push_back(std::move(current));
  }
  // A closed ring that starts and ends visible but was cut elsewhere: join its two ends.
  if (closed && first_visible && prev_visible && pieces.size() >= 2) {
    std::vector<Pixel> joined = std::move(pieces.back());
    pieces.pop_back();
    joined.insert(joined.end(), pieces.front().begin() + 1, pieces.front().end());
    pieces.front() = std::move(joined);
  }
  pieces.erase(std::remove_if(pieces.begin(), pieces.end(),
                              [](const std::vector<Pixel>& piece) { return piece.size() < 2; }),
               pieces.end());
  return pieces;
}

}  // namespace clickgo::core
