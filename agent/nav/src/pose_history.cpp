#include "clickgo/nav/pose_history.hpp"

#include <algorithm>
#include <cmath>

namespace clickgo::nav {

namespace {
bool finitePose(const core::Pose2D& p) {
  return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.yaw_rad);
}
}  // namespace

core::Pose2D interpolatePose(const core::Pose2D& a, const core::Pose2D& b, double t) {
  core::Pose2D out;
  out.x_m = a.x_m + t * (b.x_m - a.x_m);
  out.y_m = a.y_m + t * (b.y_m - a.y_m);
  out.yaw_rad = core::wrapAngle(a.yaw_rad + t * core::wrapAngle(b.yaw_rad - a.yaw_rad));
  return out;
}

PoseHistory::PoseHistory(double span_s, double max_extrapolation_s)
    : span_s_(span_s), max_extrapolation_s_(max_extrapolation_s) {}

bool PoseHistory::add(double stamp_s, const core::Pose2D& pose) {
  if (!std::isfinite(stamp_s) || !finitePose(pose))
    return false;
  if (!samples_.empty()) {
    const double newest = samples_.back().stamp_s;
    if (stamp_s < newest)
      return false;
    if (stamp_s == newest) {
      samples_.back().pose = pose;
      return true;
    }
  }
  samples_.push_back({stamp_s, pose});
  while (samples_.size() > 2 && samples_.front().stamp_s < stamp_s - span_s_) {
    samples_.pop_front();
  }
  return true;
}

std::optional<core::Pose2D> PoseHistory::at(double stamp_s) const {
  if (samples_.empty() || !std::isfinite(stamp_s))
    return std::nullopt;
  if (stamp_s < samples_.front().stamp_s)
    return std::nullopt;
  const StampedPose& newest = samples_.back();
  if (stamp_s >= newest.stamp_s) {
    if (stamp_s - newest.stamp_s > max_extrapolation_s_)
      return std::nullopt;
    if (samples_.size() < 2)
      return newest.pose;
    const StampedPose& prev = samples_[samples_.size() - 2];
    const double dt = newest.stamp_s - prev.stamp_s;
    if (dt <= 0.0)
      return newest.pose;
    return interpolatePose(prev.pose, newest.pose, 1.0 + (stamp_s - newest.stamp_s) / dt);
  }
  // First sample with stamp > stamp_s.
  auto it = std::upper_bound(samples_.begin(), samples_.end(), stamp_s,
                             [](double t, const StampedPose& s) { return t < s.stamp_s; });
  const StampedPose& b = *it;
  const StampedPose& a = *(it - 1);
  const double dt = b.stamp_s - a.stamp_s;
  const double t = dt > 0.0 ? (stamp_s - a.stamp_s) / dt : 0.0;
  return interpolatePose(a.pose, b.pose, t);
}

std::optional<StampedPose> PoseHistory::latest() const {
  if (samples_.empty())
    return std::nullopt;
  return samples_.back();
}

std::optional<double> PoseHistory::oldestStamp() const {
  if (samples_.empty())
    return std::nullopt;
  return samples_.front().stamp_s;
}

}  // namespace clickgo::nav
