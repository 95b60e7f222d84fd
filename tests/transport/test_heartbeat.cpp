#include <gtest/gtest.h>

// The heartbeat exchange and clock estimate that the console and the agent share.
#include "clickgo/transport/heartbeat.hpp"

using clickgo::transport::ClockSync;
using clickgo::transport::Heartbeat;
using clickgo::transport::HeartbeatExchange;

TEST(ClockSync, RttAndOffsetFromOneExchange) {
  ClockSync s;
  // Robot clock = console clock + 5 s; 10 ms out, 2 ms in the robot, 20 ms back.
  const double t1 = 1000.0, t2 = t1 + 0.010 + 5.0, t3 = t2 + 0.002, t4 = t1 + 0.032;
  const auto r = s.add(t1, t2, t3, t4);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->rtt_s, 0.030, 1e-9);
  EXPECT_NEAR(r->offset_s, 5.0 - 0.005, 1e-9);  // asymmetry shows as half the difference
}

TEST(ClockSync, OffsetFromTheLeastDelayedSample) {
  ClockSync s;
  const double offset = -2.5;
  double t = 50.0;
  for (double out : {0.080, 0.004, 0.150, 0.060}) {  // queueing on the way out
    const double back = 0.004;
    s.add(t, t + out + offset, t + out + offset, t + out + back);
    t += 0.2;
  }
  EXPECT_NEAR(s.offsetS(), offset, 1e-9);
  EXPECT_FALSE(s.add(10.0, 10.0, 10.0, 9.0));  // arrival before sending: rejected
  EXPECT_FALSE(s.add(10.0, 12.0, 11.0, 10.1));  // answered before it was received
  EXPECT_FALSE(s.add(10.0, 10.0, 10.0, 10.0 + ClockSync::kMaxRttS + 1.0));
}

TEST(HeartbeatExchange, EchoesThePeerAndMeasures) {
  HeartbeatExchange console("console-1");
  const double offset = 3.0;  // robot - console
  Heartbeat mine = console.makeHeartbeat(10.0);
  EXPECT_EQ(mine.sender_id, "console-1");
  EXPECT_EQ(mine.echo_seq, 0u);
  // The robot got it at console time 10.010 and answers at 10.015 (robot clock + 3).
  Heartbeat robot;
  robot.sender_id = "webot-1";
  robot.seq = 7;
  robot.send_stamp_s = 10.015 + offset;
  robot.echo_seq = mine.seq;
  robot.echo_send_stamp_s = mine.send_stamp_s;
  robot.echo_receive_stamp_s = 10.010 + offset;
  const auto s = console.onReceive(robot, 10.025);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->rtt_s, 0.020, 1e-9);
  EXPECT_NEAR(s->offset_s, offset, 1e-9);
  // The same echo again gives no second sample; our next heartbeat echoes the robot's.
  EXPECT_FALSE(console.onReceive(robot, 10.2));
  const Heartbeat next = console.makeHeartbeat(10.3);
  EXPECT_EQ(next.echo_seq, 7u);
  EXPECT_DOUBLE_EQ(next.echo_send_stamp_s, robot.send_stamp_s);
  EXPECT_DOUBLE_EQ(next.echo_receive_stamp_s, 10.2);
}

TEST(HeartbeatExchange, AForgedEchoDoesNotMoveTheClock) {
  HeartbeatExchange agent("webot_1");
  const double offset = -1.5;  // console - agent
  // A real exchange first: 10 ms each way.
  const Heartbeat h1 = agent.makeHeartbeat(100.0);
  Heartbeat c1;
  c1.seq = 1;
  c1.send_stamp_s = 100.012 + offset;
  c1.echo_seq = h1.seq;
  c1.echo_send_stamp_s = h1.send_stamp_s;
  c1.echo_receive_stamp_s = 100.010 + offset;
  ASSERT_TRUE(agent.onReceive(c1, 100.022));
  ASSERT_NEAR(agent.sync().offsetS(), offset, 1e-9);
  // Forged: a zero round trip and a 1000 s offset, echoing a sequence we sent with the
  // wrong stamp, one we never sent, and the real one again.
  const Heartbeat h2 = agent.makeHeartbeat(100.1);
  Heartbeat forged;
  forged.seq = 2;
  forged.send_stamp_s = 1100.1;
  forged.echo_seq = h2.seq;
  forged.echo_send_stamp_s = h2.send_stamp_s + 0.5;
  forged.echo_receive_stamp_s = 1100.1;
  EXPECT_FALSE(agent.onReceive(forged, 100.1));
  forged.echo_seq = 99;
  forged.echo_send_stamp_s = 100.1;
  EXPECT_FALSE(agent.onReceive(forged, 100.1));
  forged.echo_seq = h1.seq;
  forged.echo_send_stamp_s = h1.send_stamp_s;
  EXPECT_FALSE(agent.onReceive(forged, 100.2));  // already echoed once
  EXPECT_NEAR(agent.sync().offsetS(), offset, 1e-9);
  EXPECT_NEAR(agent.sync().rttS(), 0.020, 1e-9);
  // What answers which exchange: ours, another exchange's, none.
  EXPECT_TRUE(agent.answersOurs(c1));
  forged.echo_seq = 99;
  EXPECT_FALSE(agent.answersOurs(forged));
  forged.echo_seq = 0;
  EXPECT_FALSE(agent.answersOurs(forged));
}
