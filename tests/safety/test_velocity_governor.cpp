// VelocityGovernor: robot limits, acceleration, slow-down and stop zones, reversing, turning.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "clickgo/safety/velocity_governor.hpp"
#include "scan_helpers.hpp"

namespace clickgo::safety {
namespace {

using test::footprint;
using test::wallScan;

GovernorConfig config() {
  GovernorConfig c;
  c.max_speed_mps = 0.4;
  c.max_turn_rate_radps = core::degToRad(90);
  c.max_accel_mps2 = 0.5;
  return c;
}

/// Runs the governor long enough for the acceleration limit to settle.
GovernedCommand settle(VelocityGovernor& g, double v, double w, double& t) {
  GovernedCommand out;
  for (int i = 0; i < 100; ++i) {
    t += 0.05;
    out = g.govern(v, w, t);
  }
  return out;
}

TEST(VelocityGovernor, ClampsToRobotLimits) {
  VelocityGovernor g(footprint(), config());
  double t = 0;
  const auto out = settle(g, 2.0, 10.0, t);
  EXPECT_NEAR(out.v_mps, 0.4, 1e-9);
  EXPECT_NEAR(out.w_radps, core::degToRad(90), 1e-9);
  EXPECT_EQ(out.limit, Limit::speed);
  const auto back = settle(g, -3.0, -10.0, t);
  EXPECT_NEAR(back.v_mps, -0.4, 1e-9);
  EXPECT_NEAR(back.w_radps, -core::degToRad(90), 1e-9);
}

TEST(VelocityGovernor, ConfigFromRobotFile) {
  core::RobotConfig r;
  r.max_speed_mps = 0.7;
  r.max_turn_rate_dps = 45;
  r.max_accel_mps2 = 0.3;
  const auto c = governorConfigFor(r);
  EXPECT_DOUBLE_EQ(c.max_speed_mps, 0.7);
  EXPECT_NEAR(c.max_turn_rate_radps, core::kPi / 4, 1e-12);
  EXPECT_DOUBLE_EQ(c.max_accel_mps2, 0.3);
}

TEST(VelocityGovernor, AccelerationIsLimitedBrakingIsNot) {
  VelocityGovernor g(footprint(), config());
  double t = 0.0;
  g.govern(0.0, 0.0, t);
  t += 0.1;
  auto out = g.govern(0.4, 0.0, t);
  EXPECT_NEAR(out.v_mps, 0.05, 1e-9);  // 0.5 m/s^2 * 0.1 s
  EXPECT_EQ(out.limit, Limit::accel);
  t += 0.1;
  out = g.govern(0.4, 0.0, t);
  EXPECT_NEAR(out.v_mps, 0.10, 1e-9);
  settle(g, 0.4, 0.0, t);
  t += 0.05;
  out = g.govern(0.0, 0.0, t);
  EXPECT_EQ(out.v_mps, 0.0);  // braking is immediate
  // Reversing goes through zero at once, then accelerates backwards.
  settle(g, 0.4, 0.0, t);
  t += 0.1;
  out = g.govern(-0.4, 0.0, t);
  EXPECT_NEAR(out.v_mps, -0.05, 1e-9);
}

TEST(VelocityGovernor, NonFiniteGivesZero) {
  VelocityGovernor g(footprint(), config());
  double t = 0;
  settle(g, 0.3, 0.0, t);
  const auto out = g.govern(std::numeric_limits<double>::quiet_NaN(), 0.1, t + 0.05);
  EXPECT_EQ(out.v_mps, 0.0);
  EXPECT_EQ(out.w_radps, 0.0);
  EXPECT_EQ(out.limit, Limit::invalid);
  const auto inf = g.govern(0.1, std::numeric_limits<double>::infinity(), t + 0.1);
  EXPECT_EQ(inf.v_mps, 0.0);
  EXPECT_EQ(inf.limit, Limit::invalid);
}

TEST(VelocityGovernor, FreeDistanceToAWallAhead) {
  VelocityGovernor g(footprint(), config());
  g.setScan(wallScan(1.25));  // front edge at 0.25: 1.0 m free
  const double d = g.freeDistance(0.3, 0.0, 2.0);
  EXPECT_NEAR(d, 1.0, 0.021);
  EXPECT_TRUE(std::isinf(g.freeDistance(-0.3, 0.0, 2.0)));  // nothing behind
}

TEST(VelocityGovernor, FullSpeedWhenFarSlowerInSlowZoneStopInStopZone) {
  double t = 0;
  {
    VelocityGovernor g(footprint(), config());
    g.setScan(wallScan(3.0));
    const auto out = settle(g, 0.4, 0.0, t);
    EXPECT_NEAR(out.v_mps, 0.4, 1e-9);
    EXPECT_EQ(out.limit, Limit::none);
  }
  {
    VelocityGovernor g(footprint(), config());
    g.setScan(wallScan(0.25 + 0.30));  // 0.30 m free: inside the 0.5 m slow zone
    const auto out = settle(g, 0.4, 0.0, t);
    EXPECT_GT(out.v_mps, 0.05);
    EXPECT_LT(out.v_mps, 0.3);
    EXPECT_EQ(out.limit, Limit::slow_zone);
  }
  {
    VelocityGovernor g(footprint(), config());
    g.setScan(wallScan(0.25 + 0.06));  // 6 cm free: stop
    const auto out = settle(g, 0.4, 0.0, t);
    EXPECT_EQ(out.v_mps, 0.0);
    EXPECT_EQ(out.limit, Limit::obstacle);
    // Backing away from the wall is allowed.
    const auto back = settle(g, -0.2, 0.0, t);
    EXPECT_NEAR(back.v_mps, -0.2, 1e-9);
  }
}

TEST(VelocityGovernor, SpeedDecreasesMonotonicallyTowardsTheWall) {
  double previous = 1.0;
  for (double gap = 0.6; gap >= 0.1; gap -= 0.1) {
    VelocityGovernor g(footprint(), config());
    g.setScan(wallScan(0.25 + gap));
    double t = 0;
    const double v = settle(g, 0.4, 0.0, t).v_mps;
    EXPECT_LE(v, previous + 1e-9) << "gap " << gap;
    previous = v;
  }
}

TEST(VelocityGovernor, JoystickPushedAtAWallStopsShortOfIt) {
  // Closed loop: the robot drives at full stick towards a wall 1.5 m ahead of its front.
  VelocityGovernor g(footprint(), config());
  double x = 0.0, v_robot = 0.0, t = 0.0;
  const double wall = 1.75;  // wall in world x; robot front at x + 0.25
  for (int i = 0; i < 400; ++i) {
    g.setScan(wallScan(wall - x));
    t += 0.05;
    const auto out = g.govern(0.4, 0.0, t);
    // The base follows with its own acceleration limit.
    const double dv = std::clamp(out.v_mps - v_robot, -0.5 * 0.05, 0.5 * 0.05);
    v_robot = out.v_mps == 0.0 ? std::max(0.0, v_robot - 0.5 * 0.05) : v_robot + dv;
    x += v_robot * 0.05;
  }
  const double gap = wall - (x + 0.25);
  EXPECT_GT(gap, 0.0);
  EXPECT_LT(gap, 0.15);
  EXPECT_NEAR(v_robot, 0.0, 1e-9);
}

TEST(VelocityGovernor, ReversingChecksBehind) {
  VelocityGovernor g(footprint(), config());
  g.setScan(wallScan(-0.25 - 0.05, 0.0));  // wall 5 cm behind the rear edge
  double t = 0;
  EXPECT_EQ(settle(g, -0.3, 0.0, t).v_mps, 0.0);
  EXPECT_NEAR(settle(g, 0.3, 0.0, t).v_mps, 0.3, 1e-9);
}

TEST(VelocityGovernor, TurningInPlaceAllowedUnlessTheFootprintWouldHit) {
  VelocityGovernor g(footprint(), config());
  g.setScan(wallScan(0.30));  // 5 cm in front of the front edge
  double t = 0;
  EXPECT_EQ(settle(g, 0.3, 0.0, t).v_mps, 0.0);
  // The footprint's corners (radius 0.333 m) sweep past x = 0.30 when turning: blocked.
  auto turn = settle(g, 0.0, 1.0, t);
  EXPECT_EQ(turn.w_radps, 0.0);
  EXPECT_EQ(turn.limit, Limit::obstacle);
  // With the wall 0.4 m away, the corners clear it: turning is allowed.
  g.setScan(wallScan(0.40));
  turn = settle(g, 0.0, 1.0, t);
  EXPECT_NEAR(turn.w_radps, 1.0, 1e-9);
}

TEST(VelocityGovernor, SweepsAlongTheArc) {
  VelocityGovernor g(footprint(), config());
  // A post 0.6 m ahead and 0.6 m to the left: clear when driving straight, in the way of a
  // left arc of radius ~0.6 m.
  g.setObstaclePoints({{0.6, 0.6}});
  EXPECT_TRUE(std::isinf(g.freeDistance(0.3, 0.0, 1.2)));
  EXPECT_LT(g.freeDistance(0.3, 0.5, 1.2), 1.0);
}

TEST(VelocityGovernor, PointsInsideTheFootprintAreIgnored) {
  VelocityGovernor g(footprint(), config());
  g.setObstaclePoints({{0.1, 0.0}, {-0.2, 0.1}});
  double t = 0;
  EXPECT_NEAR(settle(g, 0.3, 0.0, t).v_mps, 0.3, 1e-9);
}

TEST(VelocityGovernorPeople, AWayOutOfAWalkersLineIsKeptWalkingAtThemIsNot) {
  // Someone walks straight at the robot from 1.8 m at 1.2 m/s: standing still is in their way.
  GovernorConfig c = config();
  c.escape_people = true;
  VelocityGovernor g(footprint(), c);
  g.setPeople({{{1.8, 0.0}, {-1.2, 0.0}, 0.25}});
  const double still = g.personHitTime(0.0, 0.0);
  const double backing = g.personHitTime(-0.3, 0.0);
  ASSERT_LT(still, 1.1);
  ASSERT_TRUE(std::isfinite(backing));  // backing off does not keep clear either ...
  ASSERT_GT(backing, still + 0.25);     // ... but meets them later, after braking to rest
  double t = 0.0;
  const GovernedCommand back = settle(g, -0.3, 0.0, t);
  EXPECT_NEAR(back.v_mps, -0.3, 1e-9);  // kept (without escape_people: stand still)
  c.escape_people = false;
  VelocityGovernor plain(footprint(), c);
  plain.setPeople({{{1.8, 0.0}, {-1.2, 0.0}, 0.25}});
  EXPECT_EQ(settle(plain, -0.3, 0.0, t).v_mps, 0.0);
  // Driving at them meets them sooner than standing: not kept.
  g.reset();
  const GovernedCommand at = settle(g, 0.4, 0.0, t);
  EXPECT_LE(at.v_mps, 0.0);
  EXPECT_TRUE(at.yielding);
}

TEST(VelocityGovernorPeople, SlowTowardSomeoneWhoStandsNotAwayFromThem) {
  GovernorConfig c = config();
  c.people_slow_zone_m = 0.5;
  VelocityGovernor g(footprint(), c);
  // Someone standing 0.35 m ahead and to the left of the robot's front (beside its way).
  g.setPeople({{{0.6, 0.6}, {0.0, 0.0}, 0.25}});
  double t = 0.0;
  const GovernedCommand toward = settle(g, 0.4, 0.0, t);
  EXPECT_GT(toward.v_mps, 0.0);
  EXPECT_LT(toward.v_mps, 0.3);
  // Driving away from them (backwards) is not slowed.
  g.reset();
  const GovernedCommand away = settle(g, -0.4, 0.0, t);
  EXPECT_NEAR(away.v_mps, -0.4, 1e-9);
  // Far from them: full speed.
  g.setPeople({{{3.0, 1.5}, {0.0, 0.0}, 0.25}});
  g.reset();
  EXPECT_NEAR(settle(g, 0.4, 0.0, t).v_mps, 0.4, 1e-9);
}

TEST(PointInPolygon, Square) {
  const auto fp = footprint();
  EXPECT_TRUE(core::pointInPolygon(fp, {0.0, 0.0}));
  EXPECT_TRUE(core::pointInPolygon(fp, {0.24, -0.21}));
  EXPECT_FALSE(core::pointInPolygon(fp, {0.26, 0.0}));
  EXPECT_FALSE(core::pointInPolygon(fp, {0.0, -0.23}));
}

}  // namespace
}  // namespace clickgo::safety
