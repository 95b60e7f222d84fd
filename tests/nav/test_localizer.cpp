#include <gtest/gtest.h>

#include <cmath>

#include "clickgo/nav/localizer.hpp"
#include "nav_fixture.hpp"

namespace clickgo::nav {
namespace {

double posErr(const core::Pose2D& a, const core::Pose2D& b) {
  return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m);
}

/// Drives the simulated robot on an arc in the open-space room, feeding a Localizer with
/// odometry corrupted far beyond the realistic profile (5 % scale, 3 deg/m heading drift).
struct DriftRun {
  core::Pose2D truth, raw, corrected;
  LocalizerStats stats;
};

DriftRun runDrift(bool scan_matching) {
  const sim::World w = test::world("open_space");
  sim::SimOptions so;
  so.render_camera = false;
  sim::Simulator simulator(w, test::webot(), so);
  LocalizerConfig lc;
  lc.use_scan_matching = scan_matching;
  Localizer loc(lc);
  std::optional<core::Pose2D> last_true_odom;
  core::Pose2D corrupted;
  simulator.commandVelocity(0.3, 0.12);
  for (int i = 0; i < 160; ++i) {  // 8 s
    simulator.step(0.05);
    auto o = simulator.latestOdometry();
    if (!o)
      continue;
    if (last_true_odom) {
      const core::Pose2D inc = core::compose(core::inverse(*last_true_odom), o->pose);
      const double ds = std::hypot(inc.x_m, inc.y_m);
      core::Pose2D bad = inc;
      bad.x_m *= 1.05;
      bad.y_m *= 1.05;
      bad.yaw_rad += core::degToRad(3.0) * ds;
      corrupted = core::compose(corrupted, bad);
    }
    last_true_odom = o->pose;
    agent::OdometrySample s = *o;
    s.pose = corrupted;
    loc.onOdometry(s);
    if (auto scan = simulator.takeScan())
      loc.onScan(*scan);
  }
  return {simulator.truePose(), corrupted, loc.pose(), loc.stats()};
}

TEST(Localizer, ScanMatchingCorrectsADriftingOdometry) {
  const DriftRun odo_only = runDrift(false);
  const DriftRun icp = runDrift(true);
  // Without scan matching the corrupted odometry is all we have.
  EXPECT_GT(posErr(odo_only.corrected, odo_only.truth), 0.10);
  EXPECT_LT(posErr(icp.corrected, icp.truth), 0.03);
  EXPECT_LT(std::abs(core::wrapAngle(icp.corrected.yaw_rad - icp.truth.yaw_rad)), 0.02);
  EXPECT_GT(icp.stats.matched, 50u);
  EXPECT_GE(icp.stats.keyframes, 2u);  // renewed as the robot moved
}

TEST(Localizer, RejectsAMatchAgainstAnUnrelatedScanAndKeepsOdometry) {
  Localizer loc;
  agent::OdometrySample o;
  o.stamp_s = 0.0;
  loc.onOdometry(o);
  agent::LidarScan scan;
  scan.stamp_s = 0.0;
  scan.angle_min_rad = -core::kPi;
  scan.angle_increment_rad = 2 * core::kPi / 360;
  scan.range_max_m = 6.0;
  for (int i = 0; i < 360; ++i)
    scan.ranges_m.push_back(i < 180 ? 2.0f : 3.0f);
  loc.onScan(scan);  // keyframe
  o.stamp_s = 0.1;
  loc.onOdometry(o);
  agent::LidarScan other = scan;
  other.stamp_s = 0.1;
  for (int i = 0; i < 360; ++i)
    other.ranges_m[i] = (i % 20 < 10) ? 0.5f : 5.0f;
  loc.onScan(other);
  EXPECT_EQ(loc.stats().rejected, 1u);
  EXPECT_NEAR(loc.pose().x_m, 0.0, 1e-9);
  EXPECT_NEAR(loc.pose().y_m, 0.0, 1e-9);
}

}  // namespace
}  // namespace clickgo::nav
