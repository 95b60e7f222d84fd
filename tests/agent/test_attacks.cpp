// The link trusts no peer: a real agent (in-process, real simulator, MRPT and Fast DDS) and
// several client participants in its partition. A is the console in control; B is any
// other program on the network, which never asked for anything (take_control off).
#include <gtest/gtest.h>
#include <signal.h>

#include <memory>
#include <sstream>
#include <thread>

#include "agent_test_util.hpp"
#include "clickgo/service/agent_service.hpp"
#include "clickgo/service/console_client.hpp"

namespace clickgo::service {
namespace {

using transport::CmdControl;
using transport::NavStatus;
using Command = transport::CmdControl::Command;

class Attacks : public ::testing::Test {
 protected:
  void SetUp() override {
    options_ = test::agentOptions();
    options_.log_json = true;
    agent_ = std::make_unique<AgentService>(options_, log_);
    agent_->start();
    a_ = client("console-a", true);
    b_ = client("rogue-b", false);
    ASSERT_TRUE(a_->waitForDescription(30.0, nullptr));
    ASSERT_GE(
        test::waitUntil([&] { return agent_->snapshot().controller_id == "console-a"; }, 10.0), 0.0)
        << log_.str();
    ASSERT_GE(test::waitUntil([&] { return agent_->snapshot().consoles >= 2; }, 10.0), 0.0);
  }
  void TearDown() override {
    a_.reset();
    b_.reset();
    agent_->stop();
    agent_.reset();
  }

  std::unique_ptr<ConsoleClient> client(const std::string& name, bool take_control) {
    ConsoleClientOptions c;
    c.domain_id = options_.domain_id;
    c.robot_id = options_.robot_id;
    c.client_id = name;
    c.loopback_only = true;
    c.lease_duration_s = 1.0;
    c.take_control = take_control;
    return std::make_unique<ConsoleClient>(c);
  }

  /// A drives forward by joystick until the robot moves.
  void aDrives() {
    a_->startJoystick(0.3, 0.0);
    ASSERT_GE(test::waitUntil([&] { return agent_->snapshot().commanded_v_mps > 0.1; }, 5.0), 0.0);
  }

  /// Clicks 2 m ahead (open_space's floor mark) as `who`; returns the goal id.
  void click(ConsoleClient& who, std::uint64_t goal_id) {
    transport::VideoFrame frame;
    transport::RobotDescription d;
    ASSERT_TRUE(who.waitForFrame(10.0, &frame));
    ASSERT_TRUE(a_->waitForDescription(5.0, &d));
    const auto px = test::pixelOf(d, frame, {2.0, 0.0}, {0.0, 0.0, 0.0});
    ASSERT_TRUE(px.has_value());
    who.sendGoal(goal_id, frame.frame_id, px->u, px->v);
  }

  bool logHas(const std::string& text) const { return log_.str().find(text) != std::string::npos; }

  std::stringstream log_;
  AgentOptions options_;
  std::unique_ptr<AgentService> agent_;
  std::unique_ptr<ConsoleClient> a_, b_;
};

TEST_F(Attacks, StopWinsAgainstAForgedFutureStampedMaximumSequenceSample) {
  aDrives();
  CmdControl forged;
  forged.stamp_s = ConsoleClient::wallNow() + 1e6;
  forged.seq = ~0ull;
  forged.command = Command::set_mode;
  forged.mode = "joystick";
  b_->sendControlRaw(forged);
  a_->sendControlRaw(forged);  // even from A: refused future_stamp, and it poisons nothing
  ASSERT_GE(test::waitUntil([&] { return logHas("\"future_stamp\""); }, 3.0), 0.0) << log_.str();
  a_->stopJoystick();
  a_->sendControl(Command::stop);
  EXPECT_GE(test::waitUntil([&] { return agent_->snapshot().commanded_v_mps == 0.0; }, 0.5), 0.0);
  EXPECT_EQ(agent_->snapshot().stop_cause, "operator");
}

TEST_F(Attacks, AStopFromAnyConsoleStopsTheRobotAtOnce) {
  aDrives();
  CmdControl stop;
  stop.stamp_s = std::numeric_limits<double>::quiet_NaN();  // no check may delay a stop
  stop.command = Command::stop;
  b_->sendControlRaw(stop);
  const double t0 = test::steadyNow();
  // The stop event, not the momentary cause: A's stream is new input and clears the cause at
  // its next sample (20 Hz), a window a poll can miss on a loaded machine.
  ASSERT_GE(
      test::waitUntil([&] { return logHas("\"event\":\"stop\",\"cause\":\"operator\""); }, 1.0),
      0.0)
      << log_.str();
  EXPECT_LT(test::steadyNow() - t0, 0.2);
}

TEST_F(Attacks, ANonControllersGoalVelocityResumeAndModeMoveNothing) {
  const auto start = agent_->snapshot();
  click(*b_, 77);
  b_->startJoystick(0.3, 0.5);
  b_->sendControl(Command::resume);
  b_->sendControl(Command::set_mode, "joystick");
  b_->sendControl(Command::set_joints, {}, {{"tilt", 40.0}});
  b_->sendControl(Command::take_control);  // A holds it with a live link
  ASSERT_GE(test::waitUntil([&] { return logHas("\"in_control_elsewhere\""); }, 3.0), 0.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  b_->stopJoystick();
  const auto end = agent_->snapshot();
  EXPECT_EQ(end.nav_state, "idle");
  EXPECT_EQ(end.mode, "click");
  EXPECT_EQ(end.commanded_v_mps, 0.0);
  EXPECT_NEAR(end.true_pose.x_m, start.true_pose.x_m, 1e-3);
  EXPECT_EQ(end.controller_id, "console-a");
  EXPECT_TRUE(
      logHas("\"command_refused\",\"topic\":\"clickgo/cmd_goal\",\"error\":\"not_in_control\""))
      << log_.str();
  EXPECT_TRUE(logHas("\"topic\":\"clickgo/cmd_velocity\",\"error\":\"not_in_control\""));
  EXPECT_TRUE(logHas("\"topic\":\"clickgo/cmd_control\",\"error\":\"not_in_control\""));
  // The refusal reaches the consoles, naming whose command it was.
  const std::string b_id = b_->participantId();
  EXPECT_TRUE(b_->waitForStatus(
      [&](const NavStatus& s) {
        return s.refusal == "not_in_control" && s.refused_participant == b_id;
      },
      2.0));
}

TEST_F(Attacks, AWriterThatJoinsAndLeavesChangesNothing) {
  click(*a_, 11);
  ASSERT_GE(test::waitUntil([&] { return agent_->snapshot().nav_state == "navigating"; }, 5.0),
            0.0);
  for (int i = 0; i < 3; ++i) {
    auto c = client("joins-and-leaves", false);
    c->sendVelocity(0.0, 0.0, false);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  b_.reset();  // B leaves too
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  const auto s = agent_->snapshot();
  EXPECT_EQ(s.link, "up");
  EXPECT_NE(s.nav_state, "suspended") << log_.str();
}

TEST_F(Attacks, OnlyTheControllerResumesAndAnotherTakesOverWhenItIsGone) {
  click(*a_, 21);
  ASSERT_GE(test::waitUntil([&] { return agent_->snapshot().commanded_v_mps > 0.05; }, 10.0), 0.0);
  a_.reset();  // A is gone: link lost, goal suspended
  ASSERT_GE(test::waitUntil([&] { return agent_->snapshot().nav_state == "suspended"; }, 1.0), 0.0);
  EXPECT_EQ(agent_->snapshot().link, "lost");
  EXPECT_TRUE(logHas("\"event\":\"link\",\"state\":\"lost\",\"console\":\"console-a\"}"))
      << log_.str();
  b_->sendControl(Command::resume);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_EQ(agent_->snapshot().nav_state, "suspended") << "B is not in control";
  EXPECT_EQ(agent_->snapshot().commanded_v_mps, 0.0);
  b_->sendControl(Command::take_control);
  ASSERT_GE(test::waitUntil([&] { return agent_->snapshot().controller_id == "rogue-b"; }, 2.0),
            0.0);
  b_->sendControl(Command::resume);
  EXPECT_GE(test::waitUntil([&] { return agent_->snapshot().commanded_v_mps > 0.05; }, 5.0), 0.0);
}

TEST_F(Attacks, AGoalSentRightAfterTakeControlIsAccepted) {
  a_->sendControl(Command::release_control);
  ASSERT_GE(test::waitUntil([&] { return agent_->snapshot().controller_id.empty(); }, 3.0), 0.0);
  transport::VideoFrame frame;
  ASSERT_TRUE(b_->waitForFrame(10.0, &frame));
  transport::RobotDescription d;
  ASSERT_TRUE(a_->waitForDescription(5.0, &d));
  const auto px = test::pixelOf(d, frame, {2.0, 0.0}, {0.0, 0.0, 0.0});
  ASSERT_TRUE(px.has_value());
  // No wait between the two: the agent takes them in order.
  b_->sendControl(Command::take_control);
  b_->sendGoal(31, frame.frame_id, px->u, px->v);
  EXPECT_GE(test::waitUntil([&] { return agent_->snapshot().nav_state == "navigating"; }, 5.0), 0.0)
      << log_.str();
  EXPECT_EQ(agent_->snapshot().controller_id, "rogue-b");
}

TEST_F(Attacks, AFloodIsBoundedAndAStopStillWorks) {
  aDrives();
  std::thread flood([&] {
    transport::CmdGoal g;
    for (std::uint64_t i = 0; i < 20000; ++i) {
      g.stamp_s = ConsoleClient::wallNow();
      g.goal_id = 100000 + i;
      g.u_px = 320;
      g.v_px = 400;
      b_->sendGoalRaw(g);
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  a_->stopJoystick();
  a_->sendControl(Command::stop);
  const double t0 = test::steadyNow();
  const double waited =
      test::waitUntil([&] { return agent_->snapshot().stop_cause == "operator"; }, 2.0);
  flood.join();
  ASSERT_GE(waited, 0.0);
  EXPECT_LT(test::steadyNow() - t0, 0.5);
  EXPECT_EQ(agent_->snapshot().nav_state, "idle");
  // Counted and reported, not 20,000 lines: one line per kind and second at most.
  std::size_t lines = 0;
  std::istringstream in(log_.str());
  for (std::string l; std::getline(in, l);) {
    lines += l.find("command_refused") != std::string::npos ? 1 : 0;
  }
  EXPECT_GT(lines, 0u);
  EXPECT_LT(lines, 100u);
  // Most of the 20,000 never leave B (its writer keeps the last 16); what arrives is refused.
  EXPECT_GT(agent_->snapshot().commands_refused, 10u);
}

TEST(OneAgentPerRobotId, ASecondAgentWithTheSameIdExits2) {
  const int domain = test::privateDomain();
  const std::string id = test::privateRobotId() + "dup";
  const std::vector<std::string> argv{CLICKGO_AGENT_BIN,
                                      "--robot",
                                      std::string(CLICKGO_TEST_RESOURCES) + "/robots/webot.yaml",
                                      "--world",
                                      "open_space",
                                      "--robot-id",
                                      id,
                                      "--domain",
                                      std::to_string(domain)};
  test::Child first = test::spawn(argv);
  ConsoleClientOptions c;
  c.domain_id = domain;
  c.robot_id = id;
  c.take_control = false;
  ConsoleClient watcher(c);
  ASSERT_GE(test::waitUntil([&] { return watcher.robotAnnounced(id); }, 30.0, 0.01), 0.0);
  test::Child second = test::spawn(argv);
  EXPECT_EQ(second.waitExit(20.0), 2);
  EXPECT_EQ(first.waitExit(0.5), -1) << "the first one keeps running";
  EXPECT_EQ(first.signalAndWait(SIGTERM), 0);
}

}  // namespace
}  // namespace clickgo::service
