// CommandWatchdog, StalenessMonitor, LinkMonitor, ClockOffsetEstimator, ReplayGuard.
#include <gtest/gtest.h>

#include <limits>

#include "clickgo/safety/monitors.hpp"

namespace clickgo::safety {
namespace {

TEST(CommandWatchdog, ExpiresAfterTheTimeout) {
  CommandWatchdog w(0.3);
  EXPECT_TRUE(w.expired(0.0));  // nothing fed yet
  w.feed(1.0);
  EXPECT_FALSE(w.expired(1.0));
  EXPECT_FALSE(w.expired(1.29));
  EXPECT_TRUE(w.expired(1.30));
  w.feed(1.5);
  EXPECT_FALSE(w.expired(1.6));
  w.clear();
  EXPECT_TRUE(w.expired(1.6));
}

TEST(StalenessMonitor, LidarStaleAfterHalfASecond) {
  StalenessMonitor m(0.5);
  EXPECT_TRUE(m.stale(0.0));
  m.onSample(2.0);
  EXPECT_FALSE(m.stale(2.49));
  EXPECT_TRUE(m.stale(2.5));
}

TEST(LinkMonitor, UpOnHeartbeatLostOnSilence) {
  LinkMonitor l(0.4);
  EXPECT_EQ(l.update(0.0), LinkState::never);
  l.onHeartbeat(1.0);
  EXPECT_EQ(l.update(1.0), LinkState::up);
  EXPECT_EQ(l.connectCount(), 1u);
  EXPECT_DOUBLE_EQ(*l.upSince(), 1.0);
  l.onHeartbeat(1.1);
  EXPECT_EQ(l.update(1.49), LinkState::up);
  EXPECT_EQ(l.update(1.5), LinkState::lost);
  EXPECT_EQ(l.lostReason(), "heartbeat timeout");
  l.onHeartbeat(3.0);
  EXPECT_EQ(l.update(3.0), LinkState::up);
  EXPECT_EQ(l.connectCount(), 2u);
  EXPECT_DOUBLE_EQ(*l.upSince(), 3.0);
}

TEST(LinkMonitor, LostAtOnceOnLivelinessOrUnmatch) {
  LinkMonitor l(0.4);
  l.onHeartbeat(1.0);
  l.onLiveliness(false, 1.05);
  EXPECT_EQ(l.update(1.05), LinkState::lost);
  EXPECT_EQ(l.lostReason(), "console liveliness lost");
  l.onHeartbeat(1.2);
  EXPECT_EQ(l.update(1.2), LinkState::up);
  l.onLiveliness(true, 1.25);
  EXPECT_EQ(l.update(1.25), LinkState::up);
  l.onMatched(0, 1.3);
  EXPECT_EQ(l.update(1.3), LinkState::lost);
  EXPECT_EQ(l.lostReason(), "console gone");
}

TEST(ReplayGuard, RefusesCommandsFromTheFuture) {
  ReplayGuard g(0.5, 0.5);
  // Sender clock 100 s ahead of ours: 0.4 s ahead passes, 0.6 s ahead does not, and the
  // refused one leaves the sequence state as it was.
  EXPECT_EQ(g.admit(110.4, 1, 10.0, 100.0), Admission::accepted);
  EXPECT_EQ(g.admit(1e9, ~0ull, 10.0, 100.0), Admission::future);
  EXPECT_EQ(g.admit(110.45, 2, 10.0, 100.0), Admission::accepted);
}

TEST(ReplayGuard, DropsCommandsFromBeforeTheReconnect) {
  ReplayGuard g(0.5);
  const double offset = 0.0;
  EXPECT_EQ(g.admit(10.0, 1, 10.01, offset), Admission::accepted);
  g.onReconnect(20.0);  // first heartbeat after the outage was sent at 20.0
  // Queued during the outage, delivered now: never replayed, whatever its seq.
  EXPECT_EQ(g.admit(19.9, 50, 19.95, offset), Admission::before_reconnect);
  EXPECT_EQ(g.admit(20.05, 2, 20.06, offset), Admission::accepted);
}

TEST(ReplayGuard, DropsStaleCommandsUsingTheOffset) {
  ReplayGuard g(0.5);
  // Sender clock 100 s ahead of ours.
  EXPECT_EQ(g.admit(110.0, 1, 10.1, 100.0), Admission::accepted);
  EXPECT_EQ(g.admit(110.2, 2, 10.8, 100.0), Admission::stale);     // 0.6 s old
  EXPECT_EQ(g.admit(110.5, 3, 10.9, 100.0), Admission::accepted);  // 0.4 s old
  // Without an offset the age test is skipped.
  EXPECT_EQ(g.admit(111.0, 4, 50.0, std::nullopt), Admission::accepted);
  EXPECT_EQ(g.admit(std::numeric_limits<double>::quiet_NaN(), 5, 50.0, 100.0), Admission::stale);
}

TEST(ReplayGuard, DropsRepeatedSequenceNumbers) {
  ReplayGuard g(0.5);
  EXPECT_EQ(g.admit(1.0, 5, 1.0, 0.0), Admission::accepted);
  EXPECT_EQ(g.admit(1.0, 5, 1.0, 0.0), Admission::duplicate);
  EXPECT_EQ(g.admit(0.9, 4, 1.0, 0.0), Admission::duplicate);
  EXPECT_EQ(g.admit(1.1, 6, 1.1, 0.0), Admission::accepted);
  // A restarted sender (seq from 0) with newer stamps is accepted.
  EXPECT_EQ(g.admit(1.2, 0, 1.2, 0.0), Admission::accepted);
}

TEST(Names, AreTheLogWords) {
  EXPECT_STREQ(linkStateName(LinkState::up), "up");
  EXPECT_STREQ(linkStateName(LinkState::lost), "lost");
  EXPECT_STREQ(admissionName(Admission::before_reconnect), "before_reconnect");
}

}  // namespace
}  // namespace clickgo::safety
