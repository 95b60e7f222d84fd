/// @file test_sim_robot_stepped.cpp
/// @brief Ros2SimRobot in stepped (lockstep) mode, as the bench drives it: what step()
/// publishes reaches Ros2Base / Ros2Lidar / Ros2Camera on another participant with simulated
/// stamps; cmd_vel is counted, timed and applied; the same seed and commands give the same
/// run; bad options and bad steps are refused without harm.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "clickgo/ros2/drivers.hpp"
#include "clickgo/ros2/sim_robot.hpp"
#include "clickgo/sim/world.hpp"
#include "ros2_test_util.hpp"

using namespace clickgo;
using namespace clickgo::ros2;
using namespace clickgo::ros2::test;

namespace {

Ros2SimRobotOptions steppedOptions(const Ros2Options& ros2) {
  Ros2SimRobotOptions o;
  o.robot_file = kRobotFile;
  o.world = sim::loadWorld(kWorldFile);  // in memory; world_file stays empty
  o.ros2 = ros2;
  o.stepped = true;
  o.stamp_origin_s = 0.0;
  return o;
}

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Steps until the reader has an odometry sample of this run (discovery of best-effort
/// streams takes a moment: what is written before it is lost).
bool stepUntilDiscovered(Ros2SimRobot& robot, Ros2Base& base, double dt_s) {
  const double end = steadyNow() + 20.0;
  while (steadyNow() < end) {
    const Ros2StepOutput out = robot.step(dt_s);
    if (out.odometry_stamp_s && waitFor(
                                    [&] {
                                      const auto o = base.latestOdometry();
                                      return o && o->stamp_s == *out.odometry_stamp_s;
                                    },
                                    0.1)) {
      return true;
    }
  }
  return false;
}

}  // namespace

TEST(Ros2SimRobotStepped, PublishesSimulatedStampsThatReadersOnAnotherParticipantGet) {
  const Ros2Options o = options(9, "stepped");
  Ros2SimRobot robot(steppedOptions(o));
  ASSERT_TRUE(robot.stepped());
  EXPECT_EQ(robot.stampOrigin_s(), 0.0);
  Ros2Participant participant(o);
  Ros2Base base(participant);
  const auto& lidar_cfg = robot.robot().lidar;
  Ros2Lidar lidar(participant, {lidar_cfg.x_m, lidar_cfg.y_m, lidar_cfg.yaw_deg * M_PI / 180.0},
                  lidar_cfg.z_m);
  Ros2Camera camera(participant);

  const double dt = 0.02;  // the odometry period: one odometry per step
  ASSERT_TRUE(stepUntilDiscovered(robot, base, dt));
  // Let the scan and camera readers match too (a few scans and frames may still be lost).
  for (int i = 0; i < 25; ++i) {
    robot.step(dt);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  lidar.takeScan();
  camera.takeFrame();

  // Lockstep for 2 simulated seconds: each step's samples must arrive before the next step.
  const Ros2SimRobotCounts before = robot.counts();
  int odometry = 0, scans = 0, frames = 0, missed = 0;
  const double t0 = robot.simulator().time_s();
  const auto wall0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 100; ++i) {
    const Ros2StepOutput out = robot.step(dt);
    EXPECT_NEAR(out.time_s, t0 + (i + 1) * dt, 1e-9);
    ASSERT_TRUE(out.odometry_stamp_s.has_value()) << "step " << i;
    EXPECT_NEAR(*out.odometry_stamp_s, out.time_s, 1e-9);  // simulated seconds on the wire
    ++odometry;
    missed += waitFor(
                  [&] {
                    const auto s = base.latestOdometry();
                    return s && s->stamp_s == *out.odometry_stamp_s;
                  },
                  2.0)
                  ? 0
                  : 1;
    if (out.scan_stamp_s) {
      ++scans;
      const double k = *out.scan_stamp_s * 10.0;
      EXPECT_NEAR(k, std::round(k), 1e-6) << "scan stamps are multiples of 0.1 s";
      EXPECT_LE(*out.scan_stamp_s, out.time_s + 1e-9);
      missed += waitFor(
                    [&] {
                      const auto s = lidar.takeScan();
                      return s && s->stamp_s == *out.scan_stamp_s;
                    },
                    2.0)
                    ? 0
                    : 1;
    }
    if (out.frame_stamp_s) {
      ++frames;
      ASSERT_TRUE(out.frame_id.has_value());
      EXPECT_NEAR(*out.frame_stamp_s, static_cast<double>(*out.frame_id) / 30.0, 1e-6);
      std::optional<agent::CameraFrame> f;
      missed += waitFor(
                    [&] {
                      f = camera.takeFrame();
                      return f && f->stamp_s == *out.frame_stamp_s;
                    },
                    2.0)
                    ? 0
                    : 1;
      if (f && f->stamp_s == *out.frame_stamp_s) {
        EXPECT_EQ(f->bgr.cols, robot.robot().camera.width_px);
        EXPECT_GT(cv::norm(f->bgr, cv::NORM_L1), 0.0);
      }
    }
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  EXPECT_EQ(odometry, 100);
  EXPECT_NEAR(scans, 20, 1);   // 10 Hz of simulated time
  EXPECT_NEAR(frames, 60, 1);  // 30 fps of simulated time
  EXPECT_LE(missed, 3) << "best-effort samples lost on loopback";
  const Ros2SimRobotCounts after = robot.counts();
  EXPECT_EQ(after.odometry - before.odometry, 100u);
  EXPECT_EQ(after.scans - before.scans, static_cast<std::uint64_t>(scans));
  EXPECT_EQ(after.frames - before.frames, static_cast<std::uint64_t>(frames));
  EXPECT_GT(after.joint_states, before.joint_states);
  std::printf("2 s simulated in %.2f s of wall time (%d lost)\n", wall_s, missed);
}

TEST(Ros2SimRobotStepped, CmdVelIsCountedTimedAndAppliedInLaterSteps) {
  const Ros2Options o = options(10, "steppedcmd");
  Ros2SimRobot robot(steppedOptions(o));
  Ros2Participant participant(o);
  Ros2Base base(participant);
  ASSERT_TRUE(waitFor([&] { return base.matchedCommandReaders() >= 1; }));
  for (int i = 0; i < 10; ++i) {
    robot.step(0.05);
  }
  const core::Pose2D start = robot.truePose();
  EXPECT_EQ(robot.counts().velocity_commands, 0u);
  EXPECT_TRUE(robot.velocityCommandsSince(0).empty());
  EXPECT_FALSE(robot.waitForVelocityCommands(1, 0.05));

  std::vector<double> sent_s;
  for (int i = 0; i < 10; ++i) {
    sent_s.push_back(steadyNow());
    base.commandVelocity(0.3, 0.1 * i);
  }
  ASSERT_TRUE(robot.waitForVelocityCommands(10, 10.0));
  EXPECT_EQ(robot.counts().velocity_commands, 10u);
  const auto receipts = robot.velocityCommandsSince(0);
  ASSERT_EQ(receipts.size(), 10u);
  for (std::size_t i = 0; i < receipts.size(); ++i) {
    EXPECT_EQ(receipts[i].index, i);  // reliable and in order: i-th sent is i-th received
    EXPECT_DOUBLE_EQ(receipts[i].v_mps, 0.3);
    EXPECT_DOUBLE_EQ(receipts[i].w_radps, 0.1 * static_cast<double>(i));
    EXPECT_GE(receipts[i].received_steady_s, sent_s[i]);
    EXPECT_LT(receipts[i].received_steady_s - sent_s[i], 5.0);
  }
  EXPECT_EQ(robot.velocityCommandsSince(8).size(), 2u);
  EXPECT_EQ(robot.velocityCommandsSince(8).front().index, 8u);
  EXPECT_TRUE(robot.velocityCommandsSince(10).empty());
  EXPECT_FALSE(robot.waitForVelocityCommands(11, 0.05));

  // Nothing moves until the caller steps.
  EXPECT_EQ(robot.truePose().x_m, start.x_m);
  base.commandVelocity(0.3, 0.0);
  ASSERT_TRUE(robot.waitForVelocityCommands(11, 10.0));
  for (int i = 0; i < 20; ++i) {
    robot.step(0.05);
  }
  EXPECT_GT(robot.truePose().x_m - start.x_m, 0.1);
  EXPECT_NEAR(robot.truePose().y_m, start.y_m, 0.01);
  EXPECT_GT(robot.simulator().pathLength_m(), 0.1);
  EXPECT_FALSE(robot.simulator().collided());

  // Joint commands: counted once applied, so a lockstep caller can wait for them too.
  Ros2Joints joints(participant, robot.jointOrder());
  ASSERT_TRUE(waitFor([&] { return joints.matchedCommandReaders() >= 1; }));
  EXPECT_FALSE(robot.waitForJointCommands(1, 0.05));
  joints.commandJoints({{"pan", 20.0}, {"tilt", -5.0}});
  ASSERT_TRUE(robot.waitForJointCommands(1, 10.0));
  EXPECT_NEAR(robot.simulator().joints().at("pan"), 20.0, 1e-9);
  EXPECT_NEAR(robot.simulator().joints().at("tilt"), -5.0, 1e-9);
  EXPECT_EQ(robot.counts().joint_commands, 1u);
}

TEST(Ros2SimRobotStepped, TheSameSeedAndCommandsGiveTheSameRun) {
  auto run = [](int offset, const std::string& tag, std::uint64_t seed) {
    const Ros2Options o = options(offset, tag);
    Ros2SimRobotOptions ro = steppedOptions(o);
    ro.sim.noise = sim::NoiseKind::realistic;
    ro.sim.seed = seed;
    ro.sim.render_camera = false;
    Ros2SimRobot robot(ro);
    Ros2Participant participant(o);
    Ros2Base base(participant);
    EXPECT_TRUE(waitFor([&] { return base.matchedCommandReaders() >= 1; }));
    for (int k = 0; k < 60; ++k) {
      base.commandVelocity(0.3, 0.5 * std::sin(k / 10.0));
      EXPECT_TRUE(robot.waitForVelocityCommands(static_cast<std::uint64_t>(k) + 1, 10.0));
      robot.step(0.05);  // lockstep: each step with the command of its cycle
    }
    const auto odom = robot.simulator().latestOdometry();
    return std::make_pair(robot.truePose(), odom->pose);
  };
  const auto a = run(11, "deta", 42);
  const auto b = run(12, "detb", 42);
  const auto c = run(13, "detc", 43);
  EXPECT_GT(std::hypot(a.first.x_m, a.first.y_m), 0.5);
  EXPECT_EQ(a.first.x_m, b.first.x_m);
  EXPECT_EQ(a.first.y_m, b.first.y_m);
  EXPECT_EQ(a.first.yaw_rad, b.first.yaw_rad);
  EXPECT_EQ(a.second.x_m, b.second.x_m);  // the odometry noise too
  EXPECT_EQ(a.second.yaw_rad, b.second.yaw_rad);
  EXPECT_EQ(a.first.x_m, c.first.x_m);    // the truth does not depend on the noise ...
  EXPECT_NE(a.second.x_m, c.second.x_m);  // ... the odometry does
}

TEST(Ros2SimRobotStepped, AnUnrenderedCameraStillSendsFrames) {
  const Ros2Options o = options(14, "steppedgrey");
  Ros2SimRobotOptions ro = steppedOptions(o);
  ro.sim.render_camera = false;
  Ros2SimRobot robot(ro);
  Ros2Participant participant(o);
  Ros2Camera camera(participant);
  std::optional<agent::CameraFrame> f;
  ASSERT_TRUE(waitFor(
      [&] {
        const Ros2StepOutput out = robot.step(1.0 / 30.0);
        return out.frame_stamp_s && waitFor(
                                        [&] {
                                          f = camera.takeFrame();
                                          return f && f->stamp_s == *out.frame_stamp_s;
                                        },
                                        0.2);
      },
      20.0));
  EXPECT_EQ(f->bgr.cols, robot.robot().camera.width_px);
  EXPECT_EQ(f->bgr.rows, robot.robot().camera.height_px);
  EXPECT_NEAR(f->bgr.at<cv::Vec3b>(10, 10)[1], 128, 2);  // uniform grey
  EXPECT_FALSE(robot.simulator().renderNow().empty());   // the true view, on demand
}

TEST(Ros2SimRobotStepped, BadStepsAndOptionsAreRefusedWithoutHarm) {
  const Ros2Options o = options(15, "steppedbad");
  {
    Ros2SimRobot robot(steppedOptions(o));
    robot.step(0.1);
    const double t = robot.simulator().time_s();
    for (const double bad : {-1.0, std::nan(""), HUGE_VAL}) {
      const Ros2StepOutput out = robot.step(bad);
      EXPECT_EQ(out.time_s, t);
      EXPECT_FALSE(out.odometry_stamp_s || out.scan_stamp_s || out.frame_stamp_s);
    }
    EXPECT_EQ(robot.simulator().time_s(), t);
    EXPECT_EQ(robot.step(0.0).time_s, t);
  }
  auto refused = [&](const std::function<void(Ros2SimRobotOptions&)>& change) {
    Ros2SimRobotOptions ro = steppedOptions(o);
    change(ro);
    EXPECT_THROW(Ros2SimRobot robot(ro), Ros2Error);
  };
  refused([](auto& ro) { ro.jpeg_quality = 0; });
  refused([](auto& ro) { ro.stamp_origin_s = std::nan(""); });
  refused([](auto& ro) { ro.sim.physics_dt_s = 0.0; });
  refused([](auto& ro) { ro.odom_rate_hz = -1.0; });
  refused([](auto& ro) { ro.ros2.domain_id = 999; });
}

TEST(Ros2SimRobotStepped, RealTimeModeRefusesStepAndTakesAStampOrigin) {
  const Ros2Options o = options(16, "realorigin");
  Ros2SimRobotOptions ro;
  ro.robot_file = kRobotFile;
  ro.world_file = kWorldFile;
  ro.ros2 = o;
  ro.stamp_origin_s = 1000.0;
  Ros2SimRobot robot(ro);
  EXPECT_FALSE(robot.stepped());
  EXPECT_THROW(robot.step(0.1), Ros2Error);
  Ros2Participant participant(o);
  Ros2Base base(participant);
  ASSERT_TRUE(waitFor([&] { return base.latestOdometry().has_value(); }, 30.0));
  const double stamp = base.latestOdometry()->stamp_s;
  EXPECT_GE(stamp, 1000.0);
  EXPECT_LT(stamp, 1000.0 + 60.0);  // simulated seconds since the start, not system time
}
