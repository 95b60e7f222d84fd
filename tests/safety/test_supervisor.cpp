// Supervisor: the arbitration rules on a ManualClock. The controller's link is a LinkMonitor
// fed with heartbeats here (the agent's ControlArbiter keeps one per console).
#include <gtest/gtest.h>

#include <algorithm>

#include "clickgo/safety/supervisor.hpp"
#include "scan_helpers.hpp"

namespace clickgo::safety {
namespace {

class SupervisorTest : public ::testing::Test {
 protected:
  static constexpr double kWallOffset = 1000.0;  // local wall clock - injected clock
  static constexpr double kConsoleOffset = 7.0;  // console clock - local wall clock

  SupervisorTest()
      : clock_(0.0), wall_(kWallOffset), sup_(clock_, test::footprint(), makeConfig()) {}

  static SafetyConfig makeConfig() {
    SafetyConfig c;
    c.governor.max_speed_mps = 0.4;
    c.governor.max_accel_mps2 = 0.5;
    return c;
  }

  double consoleNow() const { return wall_.now_s() + kConsoleOffset; }

  /// Advances time in 10 ms steps: scans at 10 Hz, heartbeats at 10 Hz (when alive).
  void run(double duration_s, bool console_alive = true, bool lidar_alive = true,
           bool odometry_alive = true) {
    const int n = static_cast<int>(duration_s / 0.01 + 0.5);
    for (int i = 0; i < n; ++i) {
      clock_.advance(0.01);
      wall_.advance(0.01);
      ++ticks_;
      if (odometry_alive) {
        sup_.onOdometry();  // 100 Hz
      }
      if (lidar_alive && ticks_ % 10 == 0) {
        sup_.onScan(test::emptyScan(clock_.now_s()));
      }
      if (console_alive && ticks_ % 10 == 0) {
        link_.onHeartbeat(clock_.now_s());
      }
      sup_.setLink(link_.update(clock_.now_s()));
    }
  }

  void joystick(double v, double w, bool deadman = true) {
    sup_.onJoystick({consoleNow(), ++seq_, v, w, deadman});
  }

  bool hasEvent(const std::vector<SafetyEvent>& events, SafetyEvent::Kind kind,
                const std::string& value) {
    return std::any_of(events.begin(), events.end(),
                       [&](const SafetyEvent& e) { return e.kind == kind && e.value == value; });
  }

  agent::ManualClock clock_;
  agent::ManualClock wall_;
  Supervisor sup_;
  LinkMonitor link_{0.4};
  std::uint64_t seq_ = 0;
  long ticks_ = 0;
};

TEST_F(SupervisorTest, NoMotionWithoutALink) {
  run(0.5, /*console_alive=*/false);
  EXPECT_EQ(sup_.link(), LinkState::never);
  joystick(0.3, 0.0);  // ignored: nobody is in control with a live link
  const auto out = sup_.update(0.3, 0.0, true);
  EXPECT_EQ(out.v_mps, 0.0);
  EXPECT_FALSE(out.from_joystick);
}

TEST_F(SupervisorTest, JoystickDrivesAndTheWatchdogStopsIt) {
  run(0.2);
  ASSERT_EQ(sup_.link(), LinkState::up);
  auto events = sup_.takeEvents();
  SafetyOutput out;
  for (int i = 0; i < 20; ++i) {  // 1 s of commands at 20 Hz
    joystick(0.3, 0.0);
    run(0.05);
    out = sup_.update(0.0, 0.0, false);
  }
  EXPECT_NEAR(out.v_mps, 0.3, 1e-9);
  EXPECT_TRUE(out.from_joystick);
  EXPECT_EQ(sup_.mode(), ControlMode::joystick);
  // Stream stops: still driving just before 0.3 s, stopped at 0.3 s.
  const double last_cmd = clock_.now_s() - 0.05;
  double stopped_at = -1;
  for (int i = 0; i < 60; ++i) {
    run(0.01);
    out = sup_.update(0.0, 0.0, false);
    if (out.v_mps == 0.0) {
      stopped_at = clock_.now_s() - last_cmd;
      break;
    }
  }
  ASSERT_GT(stopped_at, 0.0);
  EXPECT_LE(stopped_at, 0.3 + 1e-6);
  EXPECT_GE(stopped_at, 0.29);
  EXPECT_EQ(out.stop_cause, "watchdog");
  EXPECT_TRUE(hasEvent(sup_.takeEvents(), SafetyEvent::Kind::stop, "watchdog"));
  // The cause stays until new input (one event only), then clears.
  for (int i = 0; i < 20; ++i) {
    run(0.01);
    out = sup_.update(0.0, 0.0, false);
  }
  EXPECT_EQ(out.stop_cause, "watchdog");
  EXPECT_TRUE(sup_.takeEvents().empty());
  joystick(0.3, 0.0);
  run(0.01);
  out = sup_.update(0.0, 0.0, false);
  EXPECT_GT(out.v_mps, 0.0);
  EXPECT_EQ(out.stop_cause, "");
}

TEST_F(SupervisorTest, DeadmanReleasedOrZeroStickGivesZero) {
  run(0.2);
  joystick(0.3, 0.5, /*deadman=*/false);
  run(0.05);
  auto out = sup_.update(0.0, 0.0, false);
  EXPECT_EQ(out.v_mps, 0.0);
  EXPECT_EQ(out.w_radps, 0.0);
  // A held deadman with a zero stick does not cancel a goal; the goal keeps driving.
  joystick(0.0, 0.0, true);
  run(0.05);
  out = sup_.update(0.2, 0.0, true);
  EXPECT_FALSE(out.cancel_goal);
  EXPECT_EQ(sup_.mode(), ControlMode::click);
}

TEST_F(SupervisorTest, DeadlineMissStopsAtOnce) {
  run(0.2);
  for (int i = 0; i < 10; ++i) {
    joystick(0.3, 0.0);
    run(0.05);
    sup_.update(0.0, 0.0, false);
  }
  sup_.onCommandDeadlineMissed();
  const auto out = sup_.update(0.0, 0.0, false);
  EXPECT_EQ(out.v_mps, 0.0);
  EXPECT_EQ(out.stop_cause, "watchdog");
}

TEST_F(SupervisorTest, NavigationCommandPassesWhileAGoalIsActive) {
  run(0.2);
  SafetyOutput out;
  for (int i = 0; i < 20; ++i) {
    run(0.05);
    out = sup_.update(0.25, 0.1, true);
  }
  EXPECT_NEAR(out.v_mps, 0.25, 1e-9);
  EXPECT_NEAR(out.w_radps, 0.1, 1e-9);
  EXPECT_FALSE(out.from_joystick);
  // No goal: the navigation command is ignored.
  run(0.05);
  EXPECT_EQ(sup_.update(0.25, 0.1, false).v_mps, 0.0);
}

TEST_F(SupervisorTest, JoystickInputCancelsTheClickGoal) {
  run(0.2);
  for (int i = 0; i < 5; ++i) {
    run(0.05);
    sup_.update(0.2, 0.0, true);
  }
  joystick(0.0, 0.8);
  run(0.01);
  const auto out = sup_.update(0.2, 0.0, true);
  EXPECT_TRUE(out.cancel_goal);
  EXPECT_TRUE(out.from_joystick);
  EXPECT_GT(out.w_radps, 0.0);
  EXPECT_EQ(out.v_mps, 0.0);  // the nav command is not used any more
  EXPECT_EQ(sup_.mode(), ControlMode::joystick);
}

TEST_F(SupervisorTest, LinkLossStopsWithinHalfASecondAndSuspendsTheGoal) {
  run(0.2);
  SafetyOutput out;
  for (int i = 0; i < 10; ++i) {
    run(0.05);
    out = sup_.update(0.3, 0.0, true);
  }
  ASSERT_GT(out.v_mps, 0.0);
  sup_.takeEvents();
  // The console dies right after its last heartbeat.
  const double last_heartbeat = clock_.now_s() - 0.0;
  bool suspended = false;
  double stopped_after = -1;
  for (int i = 0; i < 100; ++i) {
    run(0.01, /*console_alive=*/false);
    if (i % 5 == 4) {  // 20 Hz control
      out = sup_.update(0.3, 0.0, !suspended);
      suspended = suspended || out.suspend_goal;
      if (out.v_mps == 0.0 && stopped_after < 0) {
        stopped_after = clock_.now_s() - last_heartbeat;
      }
    }
  }
  EXPECT_TRUE(suspended);
  ASSERT_GT(stopped_after, 0.0);
  EXPECT_LE(stopped_after, 0.5);
  EXPECT_EQ(sup_.link(), LinkState::lost);
  EXPECT_EQ(out.stop_cause, "link_lost");
  const auto events = sup_.takeEvents();
  EXPECT_TRUE(hasEvent(events, SafetyEvent::Kind::stop, "link_lost"));
}

TEST_F(SupervisorTest, LivelinessLossStopsAtOnce) {
  run(0.2);
  for (int i = 0; i < 10; ++i) {
    joystick(0.3, 0.0);
    run(0.05);
    sup_.update(0.0, 0.0, false);
  }
  link_.onLiveliness(false, clock_.now_s());
  sup_.setLink(link_.update(clock_.now_s()));
  const auto out = sup_.update(0.0, 0.0, false);
  EXPECT_EQ(out.v_mps, 0.0);
  EXPECT_EQ(sup_.link(), LinkState::lost);
}

TEST_F(SupervisorTest, StaleLidarStopsWithAReason) {
  run(0.2);
  SafetyOutput out;
  for (int i = 0; i < 10; ++i) {
    joystick(0.3, 0.0);
    run(0.05);
    out = sup_.update(0.0, 0.0, false);
  }
  ASSERT_GT(out.v_mps, 0.0);
  double stopped_after = -1;
  const double last_scan = clock_.now_s() - 0.0;
  for (int i = 0; i < 80; ++i) {
    joystick(0.3, 0.0);
    run(0.01, true, /*lidar_alive=*/false);
    out = sup_.update(0.0, 0.0, false);
    if (out.v_mps == 0.0) {
      stopped_after = clock_.now_s() - last_scan;
      break;
    }
  }
  ASSERT_GT(stopped_after, 0.0);
  EXPECT_LE(stopped_after, 0.5 + 0.1);  // last scan up to 0.1 s before
  EXPECT_EQ(out.stop_cause, "lidar_stale");
}

TEST_F(SupervisorTest, StaleOdometryStopsWithAReason) {
  run(0.2);
  joystick(0.3, 0.0);
  run(0.05);
  ASSERT_GT(sup_.update(0.0, 0.0, false).v_mps, 0.0);
  // Odometry falls silent: after 0.25 s the robot is held at zero, whatever is asked.
  SafetyOutput out;
  for (int i = 0; i < 6; ++i) {
    joystick(0.3, 0.0);
    run(0.05, true, true, /*odometry_alive=*/false);
    out = sup_.update(0.3, 0.0, true);
  }
  EXPECT_EQ(out.v_mps, 0.0);
  EXPECT_EQ(out.stop_cause, "odometry_stale");
  // It comes back: motion is allowed again.
  joystick(0.3, 0.0);
  run(0.05);
  EXPECT_GT(sup_.update(0.0, 0.0, false).v_mps, 0.0);
}

TEST_F(SupervisorTest, JoystickPushedAtAWallStops) {
  run(0.2);
  sup_.onScan(test::wallScan(0.30, clock_.now_s()));
  joystick(0.4, 0.0);
  run(0.01);
  const auto out = sup_.update(0.0, 0.0, false);
  EXPECT_EQ(out.v_mps, 0.0);
  EXPECT_EQ(out.stop_cause, "obstacle");
}

TEST_F(SupervisorTest, OperatorStopHoldsUntilNewInput) {
  run(0.2);
  for (int i = 0; i < 10; ++i) {
    joystick(0.3, 0.0);
    run(0.05);
    sup_.update(0.0, 0.0, false);
  }
  sup_.operatorStop();
  auto out = sup_.update(0.0, 0.0, false);
  EXPECT_EQ(out.v_mps, 0.0);
  EXPECT_EQ(out.stop_cause, "operator");
  joystick(0.2, 0.0);
  run(0.05);
  out = sup_.update(0.0, 0.0, false);
  EXPECT_GT(out.v_mps, 0.0);
  EXPECT_EQ(out.stop_cause, "");
}

TEST_F(SupervisorTest, AFlickeringStopCauseIsRaisedOnceUntilClearForASecond) {
  run(0.2);
  sup_.takeEvents();
  auto pushAtWall = [&](double v_mps) {
    joystick(v_mps, 0.0);
    run(0.05);
    sup_.onScan(test::wallScan(0.30, clock_.now_s()));
    return sup_.update(0.0, 0.0, false);
  };
  int stops = 0;
  auto countStops = [&] {
    for (const auto& e : sup_.takeEvents()) {
      stops += e.kind == SafetyEvent::Kind::stop && e.value == "obstacle" ? 1 : 0;
    }
  };
  for (int i = 0; i < 10; ++i) {  // 0.5 s: pushed at the wall, released, pushed, ...
    EXPECT_EQ(pushAtWall(i % 2 == 0 ? 0.4 : 0.0).stop_cause, i % 2 == 0 ? "obstacle" : "");
    countStops();
  }
  EXPECT_EQ(stops, 1) << "every flicker of the same cause raised an event";
  for (int i = 0; i < 22; ++i) {  // 1.1 s released
    pushAtWall(0.0);
  }
  countStops();
  EXPECT_EQ(pushAtWall(0.4).stop_cause, "obstacle");
  countStops();
  EXPECT_EQ(stops, 2) << "a new stop after a clear second must be raised again";
}

TEST_F(SupervisorTest, EveryOperatorStopIsRaisedEvenWithinASecond) {
  run(0.2);
  sup_.takeEvents();
  int stops = 0;
  for (int i = 0; i < 3; ++i) {  // drive, Stop, drive, Stop, ... 0.2 s apart
    joystick(0.3, 0.0);
    run(0.05);
    EXPECT_EQ(sup_.update(0.0, 0.0, false).stop_cause, "");
    sup_.operatorStop();
    EXPECT_EQ(sup_.update(0.0, 0.0, false).stop_cause, "operator");
    for (const auto& e : sup_.takeEvents()) {
      stops += e.kind == SafetyEvent::Kind::stop && e.value == "operator" ? 1 : 0;
    }
    run(0.15);
  }
  EXPECT_EQ(stops, 3);
}

}  // namespace
}  // namespace clickgo::safety
