// A real agent (the in-process service on the real simulator, MRPT and Fast DDS) and a real
// client node on a private domain (loopback only).
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <memory>
#include <sstream>
#include <thread>

#include "agent_test_util.hpp"
#include "clickgo/core/projection.hpp"
#include "clickgo/core/robot_config.hpp"
#include "clickgo/service/agent_service.hpp"
#include "clickgo/service/console_client.hpp"

namespace clickgo::service {
namespace {

using transport::CmdControl;
using transport::NavStatus;

class AgentDds : public ::testing::Test {
 protected:
  void SetUp() override { startAgent(test::agentOptions()); }
  void TearDown() override {
    client_.reset();
    if (agent_) {
      agent_->stop();
      agent_.reset();
    }
  }

  void startAgent(const AgentOptions& o) {
    options_ = o;
    options_.log_json = true;
    agent_ = std::make_unique<AgentService>(options_, log_);
    agent_->start();
    client_ = makeClient();
    ASSERT_TRUE(client_->waitForDescription(30.0, &description_)) << "no robot_description";
    ASSERT_GE(test::waitUntil([&] { return agent_->snapshot().link == "up"; }, 10.0), 0.0)
        << "link never came up\n" << log_.str();
  }

  std::unique_ptr<ConsoleClient> makeClient(bool heartbeat = true) {
    ConsoleClientOptions c;
    c.domain_id = options_.domain_id;
    c.robot_id = options_.robot_id;
    c.loopback_only = true;
    c.lease_duration_s = 1.0;
    auto client = std::make_unique<ConsoleClient>(c);
    client->setHeartbeat(heartbeat);
    return client;
  }

  /// Clicks where the world point appears on the newest frame; returns the goal id.
  std::uint64_t clickOn(ConsoleClient& client, const Eigen::Vector2d& world_point_m,
                        std::uint64_t goal_id) {
    transport::VideoFrame frame;
    EXPECT_TRUE(client.waitForFrame(10.0, &frame));
    const auto pixel = test::pixelOf(description_, frame, world_point_m, {0.0, 0.0, 0.0});
    EXPECT_TRUE(pixel.has_value()) << "point not in view";
    if (!pixel) {
      return 0;
    }
    EXPECT_GE(pixel->u, 0.0);
    EXPECT_LT(pixel->u, frame.width_px);
    EXPECT_LT(pixel->v, frame.height_px);
    client.sendGoal(goal_id, frame.frame_id, pixel->u, pixel->v);
    return goal_id;
  }

  bool waitState(ConsoleClient& client, const std::string& state, double timeout_s,
                 std::uint64_t goal_id = 0, NavStatus* out = nullptr) {
    return client.waitForStatus(
        [&](const NavStatus& s) {
          return core::navStateName(s.state) == state && (goal_id == 0 || s.goal_id == goal_id);
        },
        timeout_s, out);
  }

  std::stringstream log_;
  AgentOptions options_;
  std::unique_ptr<AgentService> agent_;
  std::unique_ptr<ConsoleClient> client_;
  transport::RobotDescription description_;
};

TEST_F(AgentDds, PublishesVideoDescriptionAndAnnouncement) {
  EXPECT_EQ(description_.robot_id, options_.robot_id);
  EXPECT_EQ(description_.robot.name, "webot");
  EXPECT_FALSE(description_.robot.footprint_m.empty());
  transport::VideoFrame frame;
  ASSERT_TRUE(client_->waitForFrame(10.0, &frame));
  EXPECT_GT(frame.data.size(), 1000u);
  EXPECT_EQ(frame.data[0], 0xFF);  // JPEG SOI marker
  EXPECT_EQ(frame.data[1], 0xD8);
  EXPECT_EQ(frame.joints_deg.count("tilt"), 1u);
  EXPECT_NEAR(frame.stamp_s, ConsoleClient::wallNow(), 2.0);
  transport::VideoFrame next;
  ASSERT_TRUE(client_->waitForFrame(5.0, &next, frame.frame_id));
  EXPECT_GT(next.frame_id, frame.frame_id);
  EXPECT_GE(test::waitUntil([&] { return client_->robotAnnounced(options_.robot_id); }, 10.0), 0.0);
  EXPECT_GE(test::waitUntil([&] { return client_->rtt().has_value(); }, 5.0), 0.0);
  EXPECT_LT(*client_->rtt(), 0.5);
  NavStatus s;
  ASSERT_TRUE(waitState(*client_, "idle", 5.0, 0, &s));
  EXPECT_EQ(s.mode, core::ControlMode::click);
}

TEST_F(AgentDds, ClickOnAFloorMarkAndTheRobotArrives) {
  const Eigen::Vector2d mark(2.0, 0.0);  // open_space's floor mark
  const std::uint64_t id = clickOn(*client_, mark, 11);
  ASSERT_NE(id, 0u);
  NavStatus s;
  ASSERT_TRUE(waitState(*client_, "navigating", 5.0, id, &s)) << "goal not accepted";
  EXPECT_TRUE(s.refusal.empty());
  EXPECT_NEAR(s.goal.x_m, 2.0, 0.1);
  ASSERT_TRUE(waitState(*client_, "arrived", 60.0, id)) << log_.str();
  const auto snap = agent_->snapshot();
  EXPECT_LT(std::hypot(snap.true_pose.x_m - mark.x(), snap.true_pose.y_m - mark.y()), 0.15);
  EXPECT_FALSE(snap.collided);
  EXPECT_GT(snap.first_motion_after_goal_s, snap.last_goal_received_s);
  EXPECT_LT(snap.first_motion_after_goal_s - snap.last_goal_received_s, 0.5);
}

TEST_F(AgentDds, JoystickStreamDrivesAndStoppingItStopsWithin300ms) {
  const double x0 = agent_->snapshot().true_pose.x_m;
  client_->startJoystick(0.3, 0.0, 20.0);
  ASSERT_GE(test::waitUntil([&] { return agent_->snapshot().true_pose.x_m > x0 + 0.2; }, 10.0),
            0.0);
  auto snap = agent_->snapshot();
  EXPECT_GT(snap.commanded_v_mps, 0.2);
  EXPECT_EQ(snap.mode, "joystick");
  client_->stopJoystick();
  const double t0 = test::steadyNow();
  const double stopped = test::waitUntil(
      [&] {
        const auto s = agent_->snapshot();
        return s.commanded_v_mps == 0.0 && s.commanded_w_radps == 0.0;
      },
      2.0);
  ASSERT_GE(stopped, 0.0);
  EXPECT_LE(test::steadyNow() - t0, 0.3 + 0.05);  // 0.3 s, plus one control period and polling
  EXPECT_EQ(agent_->snapshot().stop_cause, "watchdog");
  EXPECT_EQ(agent_->snapshot().link, "up");  // the console is still there
}

TEST_F(AgentDds, JoystickCommandsAreLimitedByTheRobotFile) {
  client_->startJoystick(3.0, 4.0, 20.0);  // plausible but far beyond the webot's limits
  double max_v = 0.0, max_w = 0.0;
  const double t0 = test::steadyNow();
  while (test::steadyNow() - t0 < 2.0) {
    const auto s = agent_->snapshot();
    max_v = std::max(max_v, std::abs(s.commanded_v_mps));
    max_w = std::max(max_w, std::abs(s.commanded_w_radps));
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  client_->stopJoystick();
  EXPECT_GT(max_v, 0.1);
  EXPECT_LE(max_v, description_.robot.max_speed_mps + 1e-9);
  EXPECT_GT(max_w, 0.1);
  EXPECT_LE(max_w, core::degToRad(description_.robot.max_turn_rate_dps) + 1e-9);
}

TEST_F(AgentDds, JoystickInputCancelsAClickGoal) {
  const std::uint64_t id = clickOn(*client_, {2.0, 0.0}, 21);
  ASSERT_TRUE(waitState(*client_, "navigating", 5.0, id));
  client_->startJoystick(0.0, 0.5, 20.0);
  NavStatus s;
  ASSERT_TRUE(waitState(*client_, "cancelled", 3.0, id, &s));
  client_->stopJoystick();
  EXPECT_GE(test::waitUntil([&] { return agent_->snapshot().mode == "joystick"; }, 2.0), 0.0);
}

TEST_F(AgentDds, DestroyingTheClientStopsTheRobotAndSuspendsTheGoalUntilResumed) {
  const std::uint64_t id = clickOn(*client_, {2.0, 0.0}, 31);
  ASSERT_TRUE(waitState(*client_, "navigating", 5.0, id));
  ASSERT_GE(test::waitUntil([&] { return agent_->snapshot().commanded_v_mps > 0.05; }, 10.0), 0.0);
  client_.reset();  // the console goes away
  const double stopped = test::waitUntil(
      [&] {
        const auto s = agent_->snapshot();
        return s.commanded_v_mps == 0.0 && s.commanded_w_radps == 0.0;
      },
      3.0);
  ASSERT_GE(stopped, 0.0);
  EXPECT_LE(stopped, 0.5);
  auto snap = agent_->snapshot();
  EXPECT_EQ(snap.link, "lost");
  EXPECT_EQ(snap.nav_state, "suspended");
  EXPECT_EQ(snap.stop_cause, "link_lost");
  // A console comes back: the robot stays put until the operator resumes.
  client_ = makeClient();
  ASSERT_GE(test::waitUntil([&] { return agent_->snapshot().link == "up"; }, 10.0), 0.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  snap = agent_->snapshot();
  EXPECT_EQ(snap.nav_state, "suspended");
  EXPECT_EQ(snap.commanded_v_mps, 0.0);
  client_->sendControl(CmdControl::Command::resume);
  ASSERT_GE(test::waitUntil([&] { return agent_->snapshot().nav_state == "navigating"; }, 5.0),
            0.0);
  EXPECT_GE(test::waitUntil([&] { return agent_->snapshot().commanded_v_mps > 0.0; }, 5.0), 0.0);
}

TEST_F(AgentDds, KillingAConsoleProcessStopsTheJoystickWithin500ms) {
  // The in-process client gives control up; a separate console process takes it and drives.
  client_->sendControl(CmdControl::Command::release_control);
  ASSERT_GE(test::waitUntil([&] { return agent_->snapshot().controller_id.empty(); }, 5.0), 0.0);
  test::Child console = test::spawn({CLICKGO_TEST_CONSOLE_BIN, std::to_string(options_.domain_id),
                                     options_.robot_id, "0.25", "0.0"});
  ASSERT_GT(console.pid, 0);
  ASSERT_GE(test::waitUntil([&] { return agent_->snapshot().commanded_v_mps > 0.1; }, 15.0), 0.0);
  EXPECT_EQ(agent_->snapshot().controller_id, "test-console-process");
  ASSERT_EQ(agent_->snapshot().link, "up");
  const double t0 = test::steadyNow();
  kill(console.pid, SIGKILL);
  const double stopped = test::waitUntil(
      [&] {
        const auto s = agent_->snapshot();
        return s.commanded_v_mps == 0.0 && s.commanded_w_radps == 0.0;
      },
      3.0);
  console.waitExit(5.0);
  ASSERT_GE(stopped, 0.0);
  EXPECT_LE(test::steadyNow() - t0, 0.5);
  EXPECT_GE(test::waitUntil([&] { return agent_->snapshot().link == "lost"; }, 0.5), 0.0);
}

TEST_F(AgentDds, KillingAConsoleProcessSuspendsTheGoalWithin500ms) {
  // A console process takes control and clicks ahead; the in-process client only watches.
  client_->sendControl(CmdControl::Command::release_control);
  ASSERT_GE(test::waitUntil([&] { return agent_->snapshot().controller_id.empty(); }, 5.0), 0.0);
  test::Child console = test::spawn(
      {CLICKGO_TEST_CONSOLE_BIN, std::to_string(options_.domain_id), options_.robot_id, "click"});
  ASSERT_GT(console.pid, 0);
  ASSERT_TRUE(waitState(*client_, "navigating", 15.0)) << "the console process clicked";
  ASSERT_GE(test::waitUntil([&] { return agent_->snapshot().commanded_v_mps > 0.05; }, 10.0), 0.0);
  EXPECT_EQ(agent_->snapshot().controller_id, "test-console-process");
  const double t0 = test::steadyNow();
  kill(console.pid, SIGKILL);
  const double suspended = test::waitUntil(
      [&] {
        const auto s = agent_->snapshot();
        return s.nav_state == "suspended" && s.commanded_v_mps == 0.0;
      },
      3.0);
  console.waitExit(5.0);
  ASSERT_GE(suspended, 0.0);
  EXPECT_LE(test::steadyNow() - t0, 0.5);
}

TEST_F(AgentDds, MalformedMessagesAreRefusedAndNeverActedOn) {
  transport::VideoFrame frame;
  ASSERT_TRUE(client_->waitForFrame(10.0, &frame));
  const auto start = agent_->snapshot();
  auto expectRefusal = [&](const std::string& code) {
    NavStatus s;
    EXPECT_TRUE(
        client_->waitForStatus([&](const NavStatus& st) { return st.refusal == code; }, 5.0, &s))
        << code;
  };
  transport::CmdGoal g;
  g.stamp_s = ConsoleClient::wallNow();
  g.goal_id = 51;
  g.frame_id = frame.frame_id;
  g.u_px = std::numeric_limits<double>::quiet_NaN();
  g.v_px = 300;
  client_->sendGoalRaw(g);
  expectRefusal("invalid_message");
  g.goal_id = 0;
  g.u_px = 320;
  client_->sendGoalRaw(g);
  expectRefusal("unknown_goal");
  client_->sendGoal(52, 999999999, 320, 400);  // a frame the agent never sent
  expectRefusal("stale_frame");
  client_->sendGoal(53, frame.frame_id, 320, 5);  // the sky
  expectRefusal("above_horizon");
  transport::CmdVelocity v;
  v.stamp_s = ConsoleClient::wallNow();
  v.seq = 1;
  v.v_mps = std::numeric_limits<double>::infinity();
  v.deadman = true;
  client_->sendVelocityRaw(v);
  // The newest velocity command replaces one not yet taken: give the agent a cycle.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  v.v_mps = 99.0;
  v.seq = 2;
  client_->sendVelocityRaw(v);
  client_->sendControl(CmdControl::Command::set_mode, "fly");
  client_->sendControl(CmdControl::Command::set_joints, {}, {{"zoom", 3.0}});
  ASSERT_GE(test::waitUntil([&] { return agent_->snapshot().commands_refused >= 8; }, 5.0), 0.0);
  EXPECT_EQ(agent_->snapshot().goals_refused, 4u);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto end = agent_->snapshot();
  EXPECT_EQ(end.nav_state, "idle");
  EXPECT_EQ(end.commanded_v_mps, 0.0);
  EXPECT_NEAR(end.true_pose.x_m, start.true_pose.x_m, 1e-3);
  EXPECT_NEAR(end.true_pose.y_m, start.true_pose.y_m, 1e-3);
  agent_->stop();
  EXPECT_NE(log_.str().find(R"("event":"goal_refused","error":"above_horizon")"), std::string::npos)
      << log_.str();
}

TEST_F(AgentDds, CommandsStampedBeforeAReconnectAreDropped) {
  const double old_stamp = ConsoleClient::wallNow();
  client_.reset();
  ASSERT_GE(test::waitUntil([&] { return agent_->snapshot().link == "lost"; }, 3.0), 0.0);
  client_ = makeClient();
  ASSERT_GE(test::waitUntil([&] { return agent_->snapshot().link == "up"; }, 10.0), 0.0);
  transport::CmdVelocity v;
  v.stamp_s = old_stamp;  // queued before the outage, delivered after it
  v.seq = 1;
  v.v_mps = 0.3;
  v.deadman = true;
  for (int i = 0; i < 10; ++i) {
    client_->sendVelocityRaw(v);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(agent_->snapshot().commanded_v_mps, 0.0);
  EXPECT_EQ(agent_->snapshot().mode, "click");
}

TEST_F(AgentDds, JoystickPushedAtAWallStopsShortOfIt) {
  // open_space's far wall is at x = 5.0; the webot's front edge is 0.22 m ahead of its origin.
  TearDown();
  AgentOptions o = test::agentOptions();
  o.realtime_factor = 4.0;
  startAgent(o);
  client_->startJoystick(0.4, 0.0, 20.0);
  const double waited = test::waitUntil(
      [&] {
        const auto s = agent_->snapshot();
        return s.true_pose.x_m > 4.0 && s.commanded_v_mps == 0.0 && s.true_v_mps == 0.0;
      },
      60.0, 0.01);
  const auto snap = agent_->snapshot();
  client_->stopJoystick();
  ASSERT_GE(waited, 0.0) << "x " << snap.true_pose.x_m;
  const double gap = 5.0 - (snap.true_pose.x_m + 0.22);
  EXPECT_GT(gap, 0.0);
  EXPECT_LT(gap, 0.15);
  EXPECT_FALSE(snap.collided);
  EXPECT_EQ(snap.stop_cause, "obstacle");
}

TEST(AgentRealtime, TheRealtimeFactorScalesSimulatedTime) {
  AgentOptions o = test::agentOptions();
  o.realtime_factor = 3.0;
  std::stringstream log;
  AgentService agent(o, log);
  agent.start();
  const double sim0 = agent.snapshot().sim_time_s;
  const double t0 = test::steadyNow();
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const double rate = (agent.snapshot().sim_time_s - sim0) / (test::steadyNow() - t0);
  agent.stop();
  EXPECT_GT(rate, 2.0);  // generous: a loaded machine may fall behind a little
  EXPECT_LT(rate, 3.2);
}

// --sim-noise realistic: the simulated robot's true camera differs from its robot file's
// calibration (docs/CONTRACT.md §Simulator and noise profiles), so a floor point appears elsewhere
// than the nominal model says; ideal: exactly where it says.
TEST(AgentSimNoise, RealisticMovesTheTrueCameraAwayFromTheCalibration) {
  double shift_px[2] = {0.0, 0.0};
  int i = 0;
  for (const char* noise : {"ideal", "realistic"}) {
    AgentOptions o = test::agentOptions();
    o.sim_noise = noise;
    o.sim_seed = 3;
    std::stringstream log;
    AgentService agent(o, log);
    const core::RobotConfig robot = core::loadRobotConfig(o.robot_file);
    const core::CameraRig rig = robot.rig();
    const core::Projector nominal(rig.camera(), rig.baseToOptical(robot.joints_deg),
                                  robot.max_range_m);
    const Eigen::Vector2d point(2.5, 0.4);  // open_space starts at the origin, facing +x
    const core::PixelHit hit = nominal.floorToPixel(point);
    ASSERT_TRUE(hit.ok());
    core::Pixel truth;
    ASSERT_TRUE(agent.truePixelOf(point, &truth));
    shift_px[i++] = std::hypot(truth.u - hit.pixel.u, truth.v - hit.pixel.v);
  }
  RecordProperty("realistic_shift_px", std::to_string(shift_px[1]));
  EXPECT_LT(shift_px[0], 0.05) << "ideal: the true camera is the calibrated one";
  EXPECT_GT(shift_px[1], 0.5) << "realistic: calibration and joint errors move the point";
}

}  // namespace
}  // namespace clickgo::service
