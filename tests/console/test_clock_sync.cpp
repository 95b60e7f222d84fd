#include <gtest/gtest.h>

#include "clickgo/console/clock_sync.hpp"

using clickgo::console::ClockSync;
using clickgo::console::HeartbeatExchange;
using clickgo::transport::Heartbeat;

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
}

TEST(HeartbeatExchange, EchoesThePeerAndMeasures) {
  HeartbeatExchange console("console-1");
  const double offset = 3.0;  // robot - console
  Heartbeat mine = console.makeHeartbeat(10.0);
  EXPECT_EQ(mine.sender_id, "console-1");
  EXPECT_EQ(mine.echo_seq, 0u);
  // Our own heartbeat looped back is ignored.
  bool from_peer = true;
  EXPECT_FALSE(console.onReceive(mine, 10.001, &from_peer));
  EXPECT_FALSE(from_peer);
  // The robot got it at console time 10.010 and answers at 10.015 (robot clock + 3).
  Heartbeat robot;
  robot.sender_id = "webot-1";
  robot.seq = 7;
  robot.send_stamp_s = 10.015 + offset;
  robot.echo_seq = mine.seq;
  robot.echo_send_stamp_s = mine.send_stamp_s;
  robot.echo_receive_stamp_s = 10.010 + offset;
  const auto s = console.onReceive(robot, 10.025, &from_peer);
  EXPECT_TRUE(from_peer);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->rtt_s, 0.020, 1e-9);
  EXPECT_NEAR(s->offset_s, offset, 1e-9);
  // The same echo again gives no second sample; our next heartbeat echoes the robot's.
  EXPECT_FALSE(console.onReceive(robot, 10.2, &from_peer));
  const Heartbeat next = console.makeHeartbeat(10.3);
  EXPECT_EQ(next.echo_seq, 7u);
  EXPECT_DOUBLE_EQ(next.echo_send_stamp_s, robot.send_stamp_s);
  EXPECT_DOUBLE_EQ(next.echo_receive_stamp_s, 10.2);
}
