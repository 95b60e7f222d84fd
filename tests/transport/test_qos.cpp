/// @file test_qos.cpp
/// @brief Stream behaviour that comes from the QoS: deadline, liveliness, announcements that
/// disappear, partitions, what a late joiner gets.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <memory>

#include "transport_test_util.hpp"

namespace clickgo::transport {
namespace {

using test::loopbackOptions;
using test::Mailbox;
using test::waitUntil;
using test::writeUntilReceived;

TEST(CmdVelocity, DeadlineMissedWhenTheWriterStops) {
  Node agent(loopbackOptions(10, "webot_1", "agent"));
  Node console(loopbackOptions(10, "webot_1", "console"));
  Mailbox<CmdVelocity> box;
  auto reader = agent.createReader<CmdVelocity>(box.callbacks());
  auto writer = console.createWriter<CmdVelocity>();
  ASSERT_TRUE(waitUntil([&] { return writer->matchedReaders() > 0; }));
  // 20 Hz for 0.5 s: well inside the 0.2 s deadline.
  // The reader keeps the last sample only, so a loaded machine may coalesce some: what
  // counts is that the last one arrives and, if the writer kept its pace, no deadline fired.
  CmdVelocity cmd{0.0, 0, 0.2, 0.0, true};
  double longest_gap_s = 0.0;
  auto last = std::chrono::steady_clock::now();
  for (int i = 0; i < 10; ++i) {
    cmd.seq = static_cast<std::uint64_t>(i);
    ASSERT_TRUE(writer->write(cmd));
    const auto now = std::chrono::steady_clock::now();
    longest_gap_s = std::max(longest_gap_s, std::chrono::duration<double>(now - last).count());
    last = now;
    waitUntil([] { return false; }, 0.05);
  }
  ASSERT_TRUE(waitUntil([&] {
    const auto s = box.samples();
    return !s.empty() && s.back().seq == 9;
  }));
  if (longest_gap_s < 0.1) {  // half the 0.2 s deadline of the stream
    EXPECT_EQ(box.deadlinesMissed(), 0) << "longest gap between writes " << longest_gap_s;
  }
  // The console stops sending (frozen, not gone): the deadline must fire.
  EXPECT_TRUE(waitUntil([&] { return box.deadlinesMissed() >= 1; }, 2.0));
  const int first = box.deadlinesMissed();
  // And keep firing every period while nothing arrives.
  EXPECT_TRUE(waitUntil([&] { return box.deadlinesMissed() > first; }, 2.0));
}

TEST(CmdVelocity, LivelinessLostWhenTheWriterNodeIsDestroyed) {
  Node agent(loopbackOptions(11, "webot_1", "agent"));
  Mailbox<CmdVelocity> box;
  auto reader = agent.createReader<CmdVelocity>(box.callbacks());
  auto console = std::make_unique<Node>(loopbackOptions(11, "webot_1", "console"));
  auto writer = console->createWriter<CmdVelocity>();
  ASSERT_TRUE(waitUntil([&] { return reader->matchedWriters() > 0; }));
  ASSERT_TRUE(writeUntilReceived(*writer, CmdVelocity{0.0, 1, 0.1, 0.0, true}, box));
  ASSERT_TRUE(waitUntil([&] {
    const auto l = box.liveliness();
    return !l.empty() && l.back();
  }));
  writer.reset();
  console.reset();
  EXPECT_TRUE(waitUntil([&] {
    const auto l = box.liveliness();
    return !l.empty() && !l.back();
  }));
  EXPECT_TRUE(waitUntil([&] { return reader->matchedWriters() == 0; }));
}

TEST(Robots, AnnouncementReachesALateJoinerAndGoesWhenTheAgentStops) {
  auto agent = std::make_unique<Node>(loopbackOptions(12, "webot_1", "agent"));
  auto announcer = agent->createWriter<RobotAnnouncement>();
  ASSERT_TRUE(announcer->write(RobotAnnouncement{"webot_1", "Webot", "webot", {"sim"}}));
  // The console starts after the announcement was written (transient local).
  Node console(loopbackOptions(12, "", "console"));
  Mailbox<RobotAnnouncement> box;
  auto reader = console.createReader<RobotAnnouncement>(box.callbacks());
  ASSERT_TRUE(waitUntil([&] { return box.count() == 1; }));
  EXPECT_EQ(box.samples().front().robot_id, "webot_1");
  EXPECT_TRUE(box.gone().empty());
  announcer.reset();
  agent.reset();
  ASSERT_TRUE(waitUntil([&] { return !box.gone().empty(); }));
  EXPECT_EQ(box.gone(), std::vector<std::string>{"webot_1"});  // once, with its id
}

TEST(Robots, TwoAgentsOneGoes) {
  auto a = std::make_unique<Node>(loopbackOptions(13, "alpha", "agent-a"));
  Node b(loopbackOptions(13, "beta", "agent-b"));
  Node console(loopbackOptions(13, "", "console"));
  Mailbox<RobotAnnouncement> box;
  auto reader = console.createReader<RobotAnnouncement>(box.callbacks());
  auto wa = a->createWriter<RobotAnnouncement>();
  auto wb = b.createWriter<RobotAnnouncement>();
  ASSERT_TRUE(waitUntil([&] { return reader->matchedWriters() == 2; }));
  wa->write(RobotAnnouncement{"alpha", "A", "webot", {}});
  wb->write(RobotAnnouncement{"beta", "B", "webot", {}});
  ASSERT_TRUE(waitUntil([&] { return box.count() == 2; }));
  wa.reset();
  a.reset();
  ASSERT_TRUE(waitUntil([&] { return !box.gone().empty(); }));
  // Give a wrong second notification a chance to show up.
  waitUntil([&] { return box.gone().size() > 1; }, 0.5);
  EXPECT_EQ(box.gone(), std::vector<std::string>{"alpha"});
}

TEST(Partitions, TwoRobotIdsDoNotSeeEachOther) {
  Node robot_a(loopbackOptions(14, "robot_a", "agent-a"));
  Node robot_b(loopbackOptions(14, "robot_b", "agent-b"));
  Node console_a(loopbackOptions(14, "robot_a", "console-a"));
  Mailbox<Odometry> box;
  auto reader = console_a.createReader<Odometry>(box.callbacks());
  auto wa = robot_a.createWriter<Odometry>();
  auto wb = robot_b.createWriter<Odometry>();
  ASSERT_TRUE(waitUntil([&] { return wa->matchedReaders() == 1; }));
  // Give the other partition time to (wrongly) match.
  waitUntil([&] { return wb->matchedReaders() > 0; }, 1.0);
  EXPECT_EQ(wb->matchedReaders(), 0);
  EXPECT_EQ(reader->matchedWriters(), 1);
  for (int i = 0; i < 20; ++i) {
    wb->write(Odometry{2.0, {}, 0.0, 0.0});
    wa->write(Odometry{1.0, {}, 0.0, 0.0});
    waitUntil([] { return false; }, 0.01);
  }
  ASSERT_TRUE(waitUntil([&] { return box.count() >= 10; }));
  for (const auto& o : box.samples()) {
    EXPECT_EQ(o.stamp_s, 1.0);
  }
}

TEST(Durability, CommandsAreNotReplayedButStatusIs) {
  Node agent(loopbackOptions(15, "webot_1", "agent"));
  Node console(loopbackOptions(15, "webot_1", "console"));
  auto goal_writer = console.createWriter<CmdGoal>();
  auto status_writer = agent.createWriter<NavStatus>();
  ASSERT_TRUE(goal_writer->write(CmdGoal{1.0, 1, 1, 10.0, 10.0, false, 0.0}));
  ASSERT_TRUE(status_writer->write(
      NavStatus{1.0, 1, core::NavState::navigating, "", "", {}, 2.0, core::ControlMode::click}));
  ASSERT_TRUE(status_writer->write(
      NavStatus{2.0, 1, core::NavState::arrived, "", "", {}, 0.0, core::ControlMode::click}));
  // Readers that join after the writes.
  Mailbox<CmdGoal> goals;
  Mailbox<NavStatus> statuses;
  auto goal_reader = agent.createReader<CmdGoal>(goals.callbacks());
  auto status_reader = console.createReader<NavStatus>(statuses.callbacks());
  ASSERT_TRUE(waitUntil([&] { return goal_reader->matchedWriters() == 1; }));
  ASSERT_TRUE(waitUntil([&] { return statuses.count() >= 1; }));
  waitUntil([&] { return goals.count() > 0 || statuses.count() > 1; }, 0.5);
  EXPECT_EQ(goals.count(), 0u) << "a goal sent before the agent joined must not be replayed";
  ASSERT_EQ(statuses.count(), 1u) << "a late console gets the current state only";
  EXPECT_EQ(statuses.samples().front().state, core::NavState::arrived);
  // New goals do arrive.
  EXPECT_TRUE(writeUntilReceived(*goal_writer, CmdGoal{3.0, 2, 2, 5.0, 5.0, false, 0.0}, goals));
  EXPECT_EQ(goals.samples().front().goal_id, 2u);
}

}  // namespace
}  // namespace clickgo::transport
