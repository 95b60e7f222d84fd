#include "clickgo/nav/localizer.hpp"

#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPosePDF.h>
#include <mrpt/slam/CICP.h>

#include <chrono>
#include <cmath>

namespace clickgo::nav {

namespace {

mrpt::poses::CPose2D toMrpt(const core::Pose2D& p) {
  return mrpt::poses::CPose2D(p.x_m, p.y_m, p.yaw_rad);
}
core::Pose2D fromMrpt(const mrpt::poses::CPose2D& p) {
  return {p.x(), p.y(), p.phi()};
}

}  // namespace

struct Localizer::Impl {
  LocalizerConfig config;
  PoseHistory raw;
  PoseHistory corrected;
  core::Pose2D correction;
  std::optional<agent::OdometrySample> latest_odom;
  LocalizerStats stats;
  mrpt::slam::CICP icp;
  mrpt::maps::CSimplePointsMap keyframe_map;
  bool has_keyframe = false;
  core::Pose2D keyframe_pose;  // corrected pose of the keyframe scan
  int consecutive_rejects = 0;

  explicit Impl(LocalizerConfig c) : config(c), raw(c.history_span_s), corrected(c.history_span_s) {
    auto& o = icp.options;
    o.ICP_algorithm = mrpt::slam::icpClassic;
    o.maxIterations = 60;
    o.thresholdDist = 0.30;
    o.thresholdAng = 0.0;
    o.ALFA = 0.5;
    o.smallestThresholdDist = 0.03;
    o.onlyUniqueRobust = false;
    o.corresponding_points_decimation = 2;
    o.skip_cov_calculation = true;
    o.skip_quality_calculation = true;
    o.doRANSAC = false;
    icp.setMinLoggingLevel(mrpt::system::LVL_ERROR);
  }

  static void fillMap(mrpt::maps::CSimplePointsMap& m, const std::vector<Eigen::Vector2d>& pts) {
    m.clear();
    m.insertionOptions.minDistBetweenLaserPoints = 0.0f;
    m.reserve(pts.size());
    for (const auto& p : pts)
      m.insertPointFast(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f);
    m.mark_as_modified();
  }

  void setKeyframe(const std::vector<Eigen::Vector2d>& pts, const core::Pose2D& pose) {
    fillMap(keyframe_map, pts);
    keyframe_pose = pose;
    has_keyframe = true;
    consecutive_rejects = 0;
    ++stats.keyframes;
  }
};

Localizer::Localizer(LocalizerConfig config) : impl_(std::make_unique<Impl>(config)) {}
Localizer::~Localizer() = default;

void Localizer::reset() {
  const LocalizerConfig c = impl_->config;
  impl_ = std::make_unique<Impl>(c);
}

void Localizer::onOdometry(const agent::OdometrySample& odom) {
  if (!std::isfinite(odom.stamp_s) || !std::isfinite(odom.pose.x_m) ||
      !std::isfinite(odom.pose.y_m) || !std::isfinite(odom.pose.yaw_rad)) {
    return;
  }
  if (!impl_->raw.add(odom.stamp_s, odom.pose))
    return;
  impl_->latest_odom = odom;
  impl_->corrected.add(odom.stamp_s, core::compose(impl_->correction, odom.pose));
}

void Localizer::onScan(const agent::LidarScan& scan) {
  Impl& d = *impl_;
  ++d.stats.scans;
  if (!d.config.use_scan_matching)
    return;
  const auto raw_at = d.raw.at(scan.stamp_s);
  if (!raw_at)
    return;
  const std::vector<Eigen::Vector2d> pts = scanPointsInBase(scan);
  if (static_cast<int>(pts.size()) < d.config.min_points)
    return;
  const core::Pose2D predicted = core::compose(d.correction, *raw_at);
  if (!d.has_keyframe) {
    d.setKeyframe(pts, predicted);
    return;
  }
  const core::Pose2D guess = core::compose(core::inverse(d.keyframe_pose), predicted);
  mrpt::maps::CSimplePointsMap current;
  Impl::fillMap(current, pts);
  mrpt::slam::CICP::TReturnInfo info;
  const auto t0 = std::chrono::steady_clock::now();
  bool accepted = false;
  core::Pose2D matched = guess;
  try {
    const auto pdf = d.icp.Align(&d.keyframe_map, &current, toMrpt(guess), info);
    if (pdf) {
      matched = fromMrpt(pdf->getMeanVal());
      const double jump = std::hypot(matched.x_m - guess.x_m, matched.y_m - guess.y_m);
      const double jump_yaw = std::abs(core::wrapAngle(matched.yaw_rad - guess.yaw_rad));
      accepted = std::isfinite(jump) && std::isfinite(jump_yaw) &&
                 info.goodness >= d.config.min_goodness && jump <= d.config.max_jump_m &&
                 jump_yaw <= d.config.max_jump_rad;
    }
  } catch (const std::exception&) {
    accepted = false;
  }
  d.stats.last_match_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  d.stats.last_goodness = info.goodness;
  core::Pose2D corrected_at_scan = predicted;
  if (accepted) {
    ++d.stats.matched;
    d.consecutive_rejects = 0;
    corrected_at_scan = core::compose(d.keyframe_pose, matched);
    d.correction = core::compose(corrected_at_scan, core::inverse(*raw_at));
    // Re-express the newest corrected sample with the new correction, so pose() follows.
    if (d.latest_odom)
      d.corrected.add(d.latest_odom->stamp_s, core::compose(d.correction, d.latest_odom->pose));
  } else {
    ++d.stats.rejected;
    ++d.consecutive_rejects;
  }
  const core::Pose2D rel = core::compose(core::inverse(d.keyframe_pose), corrected_at_scan);
  const bool far = std::hypot(rel.x_m, rel.y_m) > d.config.keyframe_distance_m ||
                   std::abs(rel.yaw_rad) > d.config.keyframe_angle_rad;
  if ((accepted && far) || d.consecutive_rejects >= 5)
    d.setKeyframe(pts, corrected_at_scan);
}

core::Pose2D Localizer::pose() const {
  const auto l = impl_->corrected.latest();
  return l ? l->pose : core::Pose2D{};
}

std::optional<core::Pose2D> Localizer::poseAt(double stamp_s) const {
  return impl_->corrected.at(stamp_s);
}

std::optional<core::Pose2D> Localizer::rawPoseAt(double stamp_s) const {
  return impl_->raw.at(stamp_s);
}

core::Pose2D Localizer::correction() const {
  return impl_->correction;
}

std::optional<agent::OdometrySample> Localizer::latestOdometry() const {
  return impl_->latest_odom;
}

const LocalizerStats& Localizer::stats() const {
  return impl_->stats;
}

}  // namespace clickgo::nav
