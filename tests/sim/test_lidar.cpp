/// @file test_lidar.cpp
/// @brief The lidar agrees with the world: walls, boxes, cylinders, movers and the bounds at
/// known distances, from the lidar pose of the robot file; noise; geometry; rate.

#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_support.hpp"

namespace clickgo::sim::test {
namespace {

agent::LidarScan firstScan(const World& w, SimOptions o = {}) {
  Simulator sim(w, webot(), o);
  auto scan = sim.takeScan();
  EXPECT_TRUE(scan.has_value());
  return scan.value_or(agent::LidarScan{});
}

TEST(Lidar, GeometryFollowsTheRobotFile) {
  const core::RobotConfig r = webot();
  const agent::LidarScan s = firstScan(emptyWorld(3.0));
  ASSERT_EQ(s.ranges_m.size(), static_cast<std::size_t>(r.lidar.beams));
  EXPECT_DOUBLE_EQ(s.angle_min_rad, -core::kPi);
  EXPECT_DOUBLE_EQ(s.angle_increment_rad, 2.0 * core::kPi / r.lidar.beams);
  EXPECT_DOUBLE_EQ(s.range_max_m, r.lidar.range_max_m);
  EXPECT_DOUBLE_EQ(s.sensor_pose.x_m, r.lidar.x_m);
  EXPECT_DOUBLE_EQ(s.sensor_z_m, r.lidar.z_m);
  EXPECT_DOUBLE_EQ(s.stamp_s, 0.0);
}

TEST(Lidar, BoundsAreSolidAtTheirDistanceFromTheSensor) {
  const core::RobotConfig r = webot();
  const agent::LidarScan s = firstScan(emptyWorld(3.0));
  const double lx = r.lidar.x_m;  // the sensor sits ahead of the base origin
  EXPECT_NEAR(beamAt(s, 0.0), 3.0 - lx, 1e-5);
  EXPECT_NEAR(beamAt(s, core::kPi / 2), 3.0, 1e-5);
  EXPECT_NEAR(beamAt(s, -core::kPi / 2), 3.0, 1e-5);
  EXPECT_NEAR(beamAt(s, -core::kPi), 3.0 + lx, 1e-5);
  EXPECT_NEAR(beamAt(s, core::kPi / 4), (3.0 - lx) * std::sqrt(2.0), 1e-4);
  // Every beam returns in a closed room smaller than the range.
  for (float v : s.ranges_m) {
    EXPECT_TRUE(std::isfinite(v) && v > 0.0f);
  }
}

TEST(Lidar, BeyondRangeIsNoReturn) {
  const agent::LidarScan s = firstScan(emptyWorld(50.0));
  for (float v : s.ranges_m) {
    EXPECT_TRUE(std::isnan(v));
  }
}

TEST(Lidar, WallInFrontAtAKnownDistance) {
  World w = emptyWorld(20.0);
  w.obstacles.push_back(wall(2.0, -3.0, 2.0, 3.0, 0.2, 2.0));  // face at x = 1.9
  const double lx = webot().lidar.x_m;
  const agent::LidarScan s = firstScan(w);
  EXPECT_NEAR(beamAt(s, 0.0), 1.9 - lx, 1e-5);
  const double a = core::degToRad(30.0);
  EXPECT_NEAR(beamAt(s, a), (1.9 - lx) / std::cos(a), 1e-4);
  // With realistic noise the same beam is within 5 sigma (1 cm).
  SimOptions o;
  o.noise = NoiseKind::realistic;
  o.seed = 7;
  const agent::LidarScan n = firstScan(w, o);
  EXPECT_NEAR(beamAt(n, 0.0), 1.9 - lx, 0.05);
}

TEST(Lidar, CylinderAndRotatedBox) {
  World w = emptyWorld(20.0);
  w.obstacles.push_back(cylinder(0.0, 2.0, 0.3, 1.0));         // left
  w.obstacles.push_back(box(0.0, -2.0, 1.0, 1.0, 1.0, 45.0));  // right, a corner toward us
  const agent::LidarScan s = firstScan(w);
  const double lx = webot().lidar.x_m;
  // Beam toward the cylinder centre from the sensor at (lx, 0).
  const double a = std::atan2(2.0, -lx);
  EXPECT_NEAR(beamAt(s, a), std::hypot(lx, 2.0) - 0.3, 1e-3);
  // The diamond's near corner is at (0, -2 + sqrt(0.5)).
  const double ya = -2.0 + std::sqrt(0.5);
  const double b = std::atan2(ya, -lx);
  EXPECT_NEAR(beamAt(s, b), std::hypot(lx, ya), 2e-2);  // beam 1 deg from the corner
}

TEST(Lidar, ObstaclesLowerThanTheSensorAreNotSeen) {
  World w = emptyWorld(5.0);
  const double z = webot().lidar.z_m;
  w.obstacles.push_back(box(2.0, 0.0, 0.4, 0.4, z * 0.5));  // a low step
  w.obstacles.push_back(box(0.0, 2.0, 0.4, 0.4, z * 2.0));  // a tall box
  const agent::LidarScan s = firstScan(w);
  EXPECT_NEAR(beamAt(s, 0.0), 5.0 - webot().lidar.x_m, 1e-4);  // bounds behind the step
  EXPECT_LT(beamAt(s, std::atan2(2.0, -webot().lidar.x_m)), 2.0);
}

TEST(Lidar, SeesTheMoverWhereItIsNow) {
  World w = emptyWorld(5.0);
  Mover m;
  m.radius_m = 0.25;
  m.speed_mps = 1.0;
  m.path_m = {{3.0, -4.0}, {3.0, 4.0}};
  w.movers.push_back(m);
  Simulator sim(w, webot(), {});
  sim.step(4.0);  // the mover is at (3, 0) now
  const auto s = sim.takeScan();
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->stamp_s, 4.0, 1e-9);
  EXPECT_NEAR(beamAt(*s, 0.0), 3.0 - 0.25 - webot().lidar.x_m, 1e-3);
  sim.step(2.0);  // now at (3, 2): the forward beam is clear again
  const auto s2 = sim.takeScan();
  ASSERT_TRUE(s2);
  EXPECT_NEAR(beamAt(*s2, 0.0), 5.0 - webot().lidar.x_m, 1e-3);
}

TEST(Lidar, FollowsTheRobotPose) {
  World w = emptyWorld(5.0);
  w.start = {1.0, -1.0, core::kPi / 2};  // facing +y
  const agent::LidarScan s = firstScan(w);
  const double lx = webot().lidar.x_m;
  EXPECT_NEAR(beamAt(s, 0.0), 5.0 - (-1.0 + lx), 1e-5);  // toward y = 5
  EXPECT_NEAR(beamAt(s, -core::kPi / 2), 4.0, 1e-5);     // right = +x toward x = 5
}

TEST(Lidar, NoiseIsGaussianWithTheProfileSigmaAndReproducible) {
  World w = emptyWorld(3.0);
  SimOptions o;
  o.noise = NoiseKind::realistic;
  o.seed = 11;
  Simulator sim(w, webot(), o);
  const agent::LidarScan ideal = firstScan(w);
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  std::vector<float> first;
  for (int k = 0; k < 20; ++k) {
    sim.step(0.1);
    const auto s = sim.takeScan();
    ASSERT_TRUE(s);
    if (k == 0) {
      first = s->ranges_m;
    }
    for (std::size_t i = 0; i < s->ranges_m.size(); ++i) {
      const double e = s->ranges_m[i] - ideal.ranges_m[i];
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  const double mean = sum / n;
  const double sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.001);
  EXPECT_NEAR(sigma, 0.01, 0.001);
  Simulator again(w, webot(), o);
  again.step(0.1);
  EXPECT_EQ(again.takeScan()->ranges_m, first);  // same seed, same noise
}

TEST(Lidar, TenScansPerSecondNewestOnly) {
  Simulator sim(emptyWorld(3.0), webot(), {});
  ASSERT_TRUE(sim.takeScan());  // t = 0
  EXPECT_FALSE(sim.takeScan());
  int count = 0;
  double last = 0.0;
  for (int i = 0; i < 200; ++i) {
    sim.step(0.01);
    if (auto s = sim.takeScan()) {
      ++count;
      EXPECT_NEAR(s->stamp_s - last, 0.1, 1e-9);
      last = s->stamp_s;
    }
  }
  EXPECT_EQ(count, 20);
  sim.step(1.0);  // ten scans were due; only the newest is kept
  const auto s = sim.takeScan();
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->stamp_s, 3.0, 1e-9);
  EXPECT_FALSE(sim.takeScan());
}

}  // namespace
}  // namespace clickgo::sim::test
