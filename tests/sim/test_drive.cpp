/// @file test_drive.cpp
/// @brief Differential drive: limits from the true robot, exact arcs, the last command held,
/// odometry (ideal = truth, realistic = deterministic drift), collisions, movers, noise draw.

#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_support.hpp"

namespace clickgo::sim::test {
namespace {

/// The truth in the odometry frame (the start pose).
core::Pose2D truthInOdom(const Simulator& sim) {
  return core::compose(core::inverse(sim.world().start), sim.truePose());
}

TEST(Drive, SpeedAndAccelerationLimitsOfTheRobot) {
  const core::RobotConfig r = webot();
  Simulator sim(emptyWorld(30.0), r, {});
  sim.commandVelocity(10.0, 0.0);  // far above the limit
  double prev_v = 0.0;
  for (int i = 0; i < 20; ++i) {
    sim.step(0.05);
    const double v = sim.latestOdometry()->v_mps;
    EXPECT_LE(v - prev_v, r.max_accel_mps2 * 0.05 + 1e-9);
    EXPECT_LE(v, r.max_speed_mps + 1e-12);
    prev_v = v;
  }
  EXPECT_NEAR(prev_v, r.max_speed_mps, 1e-9);
  // Distance: ramp (v^2 / 2a) then cruise, exactly.
  const double t_ramp = r.max_speed_mps / r.max_accel_mps2;
  const double expected =
      0.5 * r.max_accel_mps2 * t_ramp * t_ramp + r.max_speed_mps * (1.0 - t_ramp);
  EXPECT_NEAR(sim.truePose().x_m, expected, 2e-3);
  EXPECT_NEAR(sim.truePose().y_m, 0.0, 1e-12);
  EXPECT_NEAR(sim.pathLength_m(), sim.truePose().x_m, 1e-9);
  // Braking obeys the same limit.
  sim.commandVelocity(0.0, 0.0);
  sim.step(0.1);
  EXPECT_NEAR(sim.latestOdometry()->v_mps, r.max_speed_mps - r.max_accel_mps2 * 0.1, 1e-9);
}

TEST(Drive, TurnRateAndAngularAccelerationLimits) {
  const core::RobotConfig r = webot();
  Simulator sim(emptyWorld(30.0), r, {});
  sim.commandVelocity(0.0, -20.0);
  const double w_max = core::degToRad(r.max_turn_rate_dps);
  const double alpha = r.max_accel_mps2 / 0.25;  // documented derivation
  sim.step(0.1);
  EXPECT_NEAR(sim.latestOdometry()->w_radps, -alpha * 0.1, 1e-9);
  sim.step(3.0);
  EXPECT_NEAR(sim.latestOdometry()->w_radps, -w_max, 1e-9);
  EXPECT_NEAR(sim.truePose().x_m, 0.0, 1e-12);  // turning on the spot
}

TEST(Drive, ExactArcsCloseACircle) {
  Simulator sim(emptyWorld(30.0), webot(), {});
  const double v = 0.3, w = 0.5;
  sim.commandVelocity(v, w);
  sim.step(5.0);  // reach the steady state (both ramps are done well before)
  const core::Pose2D p0 = sim.truePose();
  sim.step(2.0 * core::kPi / w);  // one full turn at constant (v, w)
  const core::Pose2D p1 = sim.truePose();
  EXPECT_NEAR(p1.x_m, p0.x_m, 1e-6);
  EXPECT_NEAR(p1.y_m, p0.y_m, 1e-6);
  EXPECT_NEAR(core::wrapAngle(p1.yaw_rad - p0.yaw_rad), 0.0, 1e-6);
  // The circle's radius is v / w: the pose a half turn away is 2 v / w across.
  sim.step(core::kPi / w);
  const core::Pose2D p2 = sim.truePose();
  EXPECT_NEAR(std::hypot(p2.x_m - p0.x_m, p2.y_m - p0.y_m), 2.0 * v / w, 1e-6);
}

TEST(Drive, HoldsTheLastCommand) {
  Simulator sim(emptyWorld(30.0), webot(), {});
  sim.commandVelocity(0.2, 0.0);
  sim.step(10.0);  // no command for 10 s: the base is not the watchdog
  EXPECT_NEAR(sim.latestOdometry()->v_mps, 0.2, 1e-12);
  EXPECT_GT(sim.truePose().x_m, 1.8);
  sim.commandVelocity(std::nan(""), 0.0);  // bad input stops the base, never crashes
  sim.step(2.0);
  EXPECT_EQ(sim.latestOdometry()->v_mps, 0.0);
}

TEST(Drive, IdealOdometryEqualsTheTruth) {
  World w = emptyWorld(30.0);
  w.start = {1.0, -2.0, 0.7};
  Simulator sim(w, webot(), {});
  const double cmds[][2] = {{0.4, 0.0}, {0.3, 0.8}, {0.0, -1.2}, {-0.2, 0.3}, {0.35, -0.4}};
  for (const auto& c : cmds) {
    sim.commandVelocity(c[0], c[1]);
    sim.step(2.5);
  }
  const core::Pose2D odo = sim.latestOdometry()->pose;
  const core::Pose2D truth = truthInOdom(sim);
  EXPECT_NEAR(odo.x_m, truth.x_m, 1e-9);
  EXPECT_NEAR(odo.y_m, truth.y_m, 1e-9);
  EXPECT_NEAR(core::wrapAngle(odo.yaw_rad - truth.yaw_rad), 0.0, 1e-9);
  EXPECT_NEAR(sim.latestOdometry()->stamp_s, sim.time_s(), 1e-12);
}

core::Pose2D driveSquare(std::uint64_t seed, double* path_m, core::Pose2D* truth, NoiseDraw* draw) {
  SimOptions o;
  o.noise = NoiseKind::realistic;
  o.seed = seed;
  Simulator sim(emptyWorld(30.0), webot(), o);
  for (int side = 0; side < 4; ++side) {
    sim.commandVelocity(0.4, 0.0);
    sim.step(5.0);
    sim.commandVelocity(0.0, 1.0);
    sim.step(1.5);
  }
  sim.commandVelocity(0.0, 0.0);
  sim.step(2.0);
  *path_m = sim.pathLength_m();
  *truth = truthInOdom(sim);
  *draw = sim.noise();
  return sim.latestOdometry()->pose;
}

TEST(Drive, RealisticOdometryDriftsDeterministicallyPerSeed) {
  double path_a = 0.0, path_b = 0.0, path_c = 0.0;
  core::Pose2D truth_a, truth_b, truth_c;
  NoiseDraw na, nb, nc;
  const core::Pose2D a = driveSquare(42, &path_a, &truth_a, &na);
  const core::Pose2D b = driveSquare(42, &path_b, &truth_b, &nb);
  const core::Pose2D c = driveSquare(43, &path_c, &truth_c, &nc);
  EXPECT_EQ(a.x_m, b.x_m);  // a seed reproduces a run, bit for bit
  EXPECT_EQ(a.y_m, b.y_m);
  EXPECT_EQ(a.yaw_rad, b.yaw_rad);
  EXPECT_NE(a.x_m, c.x_m);
  // The drift is there and has the size of the draw: heading error = drift x distance.
  const double dyaw = core::wrapAngle(a.yaw_rad - truth_a.yaw_rad);
  EXPECT_NEAR(dyaw, na.odom_heading_drift_rad_per_m * path_a, 1e-6);
  EXPECT_GT(std::hypot(a.x_m - truth_a.x_m, a.y_m - truth_a.y_m), 1e-4);
}

TEST(Drive, OdometryScaleErrorOnAStraightLine) {
  SimOptions o;
  o.noise = NoiseKind::realistic;
  o.seed = 9;
  Simulator sim(emptyWorld(30.0), webot(), o);
  sim.commandVelocity(0.3, 0.0);
  sim.step(10.0);
  const auto odo = sim.latestOdometry()->pose;
  const double s = 1.0 + sim.noise().odom_scale_error;
  // Along a straight line with a constant heading drift the odometry is an arc of length
  // s * d turning by drift * d.
  const double d = sim.pathLength_m();
  const double turn = sim.noise().odom_heading_drift_rad_per_m * d;
  const double chord = std::abs(turn) > 1e-12 ? s * d * std::sin(turn / 2) / (turn / 2) : s * d;
  EXPECT_NEAR(std::hypot(odo.x_m, odo.y_m), chord, 1e-6);
  EXPECT_NEAR(odo.yaw_rad, turn, 1e-9);
}

TEST(Drive, CollisionLatchesAndStopsTheRobotOutsideTheObstacle) {
  World w = emptyWorld(30.0);
  w.obstacles.push_back(wall(1.5, -2.0, 1.5, 2.0, 0.1, 1.0));  // face at x = 1.45
  Simulator sim(w, webot(), {});
  sim.commandVelocity(0.4, 0.0);
  sim.step(3.0);
  EXPECT_FALSE(sim.collided());
  EXPECT_FALSE(sim.firstCollision());
  sim.step(5.0);
  EXPECT_TRUE(sim.collided());
  ASSERT_TRUE(sim.firstCollision());
  EXPECT_EQ(sim.firstCollision()->what, "obstacle 0");
  EXPECT_NEAR(sim.firstCollision()->v_mps, 0.4, 1e-9);
  const double front = webot().footprint_m[0].x();
  EXPECT_LE(sim.truePose().x_m + front, 1.45);  // never passes through
  EXPECT_GT(sim.truePose().x_m + front, 1.40);  // stopped at the wall
  EXPECT_EQ(sim.latestOdometry()->v_mps, 0.0);
  const double x = sim.truePose().x_m;
  sim.step(2.0);
  EXPECT_EQ(sim.truePose().x_m, x);  // still held by the wall
  sim.commandVelocity(-0.2, 0.0);    // backing off is possible; the flag stays latched
  sim.step(1.0);
  EXPECT_LT(sim.truePose().x_m, x);
  EXPECT_TRUE(sim.collided());
}

TEST(Drive, BoundsAndCylindersCollideToo) {
  {
    Simulator sim(emptyWorld(2.0), webot(), {});
    sim.commandVelocity(0.0, 0.0);
    sim.commandVelocity(-0.4, 0.0);
    sim.step(10.0);
    EXPECT_TRUE(sim.collided());
    EXPECT_GT(sim.truePose().x_m + webot().footprint_m[1].x(), -2.0);
    EXPECT_EQ(sim.firstCollision()->what, "bounds");
  }
  {
    World w = emptyWorld(30.0);
    w.obstacles.push_back(cylinder(2.0, 0.1, 0.2, 1.0));
    Simulator sim(w, webot(), {});
    sim.commandVelocity(0.4, 0.0);
    sim.step(10.0);
    EXPECT_TRUE(sim.collided());
    EXPECT_LT(sim.truePose().x_m, 2.0 - 0.2);
  }
}

TEST(Drive, MoversGoBackAndForthAndCanHitAStandingRobot) {
  Mover m;
  m.speed_mps = 0.5;
  m.path_m = {{0.0, 0.0}, {2.0, 0.0}, {2.0, 1.0}};  // 3 m long
  EXPECT_TRUE(m.positionAt(0.0).isApprox(Eigen::Vector2d(0.0, 0.0)));
  EXPECT_TRUE(m.positionAt(2.0).isApprox(Eigen::Vector2d(1.0, 0.0)));
  EXPECT_TRUE(m.positionAt(5.0).isApprox(Eigen::Vector2d(2.0, 0.5)));
  EXPECT_TRUE(m.positionAt(6.0).isApprox(Eigen::Vector2d(2.0, 1.0)));   // the far end
  EXPECT_TRUE(m.positionAt(8.0).isApprox(Eigen::Vector2d(2.0, 0.0)));   // on its way back
  EXPECT_TRUE(m.positionAt(12.0).isApprox(Eigen::Vector2d(0.0, 0.0)));  // home again
}

TEST(Drive, MoversThatDoNotYieldWalkIntoTheRobotThenTurnBack) {
  World w = emptyWorld(5.0);
  Mover person;
  person.speed_mps = 0.8;
  person.path_m = {{4.0, 0.0}, {-4.0, 0.0}};  // walks straight at the robot
  w.movers.push_back(person);
  Simulator sim(w, webot(), {});
  sim.step(3.0);
  EXPECT_TRUE(sim.moverPositions()[0].isApprox(Eigen::Vector2d(4.0 - 0.8 * 3.0, 0.0)));
  EXPECT_FALSE(sim.collided());
  sim.step(2.0);  // it reaches the robot at about 4.4 s: a contact, the robot at rest
  ASSERT_TRUE(sim.collided());
  ASSERT_TRUE(sim.firstContact(ContactKind::robot_still));
  EXPECT_FALSE(sim.firstContact(ContactKind::robot_moving));
  EXPECT_EQ(sim.firstCollision()->what, "mover 0");
  const double front = webot().footprint_m[0].x();
  const double waiting_x = sim.moverPositions()[0].x();
  EXPECT_NEAR(waiting_x, front + person.radius_m, 0.01);  // touching, not through it
  EXPECT_GE(waiting_x, front + person.radius_m);
  sim.takeScan();
  sim.step(0.1);
  EXPECT_NEAR(beamAt(*sim.takeScan(), 0.0), waiting_x - 0.25 - webot().lidar.x_m, 1e-3);
  sim.step(0.9);  // blocked by the robot's body 1.6 s: still there
  EXPECT_EQ(sim.moverPositions()[0].x(), waiting_x);
  sim.step(1.0);  // gave up at 2 s and walks back
  EXPECT_GT(sim.moverPositions()[0].x(), waiting_x + 0.4);
}

TEST(Drive, TheRobotCanHitAMover) {
  World w = emptyWorld(5.0);
  Mover person;
  person.speed_mps = 0.0;  // standing
  person.path_m = {{2.0, 0.0}, {2.0, 1.0}};
  w.movers.push_back(person);
  Simulator sim(w, webot(), {});
  sim.commandVelocity(0.4, 0.0);
  sim.step(8.0);
  EXPECT_TRUE(sim.collided());
  ASSERT_TRUE(sim.firstCollision());
  EXPECT_EQ(sim.firstCollision()->what, "mover 0");
  EXPECT_LE(sim.truePose().x_m + webot().footprint_m[0].x(), 2.0 - 0.25);
}

TEST(Noise, IdealIsZeroRealisticFollowsTheContract) {
  const core::RobotConfig r = webot();
  std::mt19937_64 rng(1);
  const NoiseDraw ideal = drawNoise(NoiseKind::ideal, r, rng);
  EXPECT_EQ(ideal.click_sigma_px, 0.0);
  EXPECT_EQ(ideal.fx_scale, 1.0);
  EXPECT_EQ(ideal.odom_scale_error, 0.0);
  EXPECT_EQ(ideal.lidar_sigma_m, 0.0);
  for (const auto& [name, v] : ideal.joint_offsets_deg) {
    EXPECT_EQ(v, 0.0) << name;
  }
  EXPECT_EQ(parseNoiseKind("realistic"), NoiseKind::realistic);
  EXPECT_THROW(parseNoiseKind("noisy"), std::invalid_argument);
  // Statistics over many draws.
  const int n = 4000;
  double fx2 = 0, cx2 = 0, k12 = 0, j2 = 0, sc2 = 0, dr2 = 0;
  for (int i = 0; i < n; ++i) {
    std::mt19937_64 g(static_cast<std::uint64_t>(i));
    const NoiseDraw d = drawNoise(NoiseKind::realistic, r, g);
    EXPECT_EQ(d.click_sigma_px, 1.5);
    EXPECT_EQ(d.lidar_sigma_m, 0.01);
    fx2 += (d.fx_scale - 1) * (d.fx_scale - 1);
    cx2 += d.cx_offset_px * d.cx_offset_px;
    k12 += d.k1_offset * d.k1_offset;
    j2 += d.joint_offsets_deg.at("tilt") * d.joint_offsets_deg.at("tilt");
    sc2 += d.odom_scale_error * d.odom_scale_error;
    dr2 += d.odom_heading_drift_rad_per_m * d.odom_heading_drift_rad_per_m;
  }
  EXPECT_NEAR(std::sqrt(fx2 / n), 0.005, 0.0005);
  EXPECT_NEAR(std::sqrt(cx2 / n), 1.5, 0.15);
  EXPECT_NEAR(std::sqrt(k12 / n), 0.01, 0.001);
  EXPECT_NEAR(std::sqrt(j2 / n), 0.3, 0.03);
  EXPECT_NEAR(std::sqrt(sc2 / n), 0.01, 0.001);
  EXPECT_NEAR(std::sqrt(dr2 / n), core::degToRad(1.0), core::degToRad(0.1));
  // Same seed, same draw.
  std::mt19937_64 g1(77), g2(77);
  const NoiseDraw a = drawNoise(NoiseKind::realistic, r, g1);
  const NoiseDraw b = drawNoise(NoiseKind::realistic, r, g2);
  EXPECT_EQ(a.fx_scale, b.fx_scale);
  EXPECT_EQ(a.joint_offsets_deg, b.joint_offsets_deg);
}

}  // namespace
}  // namespace clickgo::sim::test
