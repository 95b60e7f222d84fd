/// @file test_link_meter.cpp
/// @brief The console's link reports: window, frame ids, bytes, delay and its spread.

#include <gtest/gtest.h>

#include "clickgo/transport/link_meter.hpp"

namespace clickgo::transport {
namespace {

TEST(LinkMeter, OneReportAPeriodWithWhatArrived) {
  LinkMeter m(1.0);
  // The robot's clock is 100 s ahead; every frame takes 80 ms, every fifth 120 ms.
  for (int i = 0; i < 30; ++i) {
    const double capture = 100.0 + i / 30.0;
    const double delay = i % 5 == 0 ? 0.120 : 0.080;
    m.onFrame(static_cast<std::uint64_t>(10 + i), 1000, capture, capture - 100.0 + delay, 100.0);
    if (i < 29) {
      EXPECT_FALSE(m.report(capture - 100.0 + delay, 0.15, false));
    }
  }
  const auto r = m.report(1.2, 0.15, false);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->seq, 1u);
  EXPECT_EQ(r->frames_received, 30u);
  EXPECT_EQ(r->first_frame_id, 10u);
  EXPECT_EQ(r->last_frame_id, 39u);
  EXPECT_EQ(r->bytes_received, 30000u);
  EXPECT_NEAR(r->delay_p50_ms, 80.0, 1e-6);
  EXPECT_NEAR(r->jitter_ms, 40.0, 1e-6);  // p90 - p10
  EXPECT_NEAR(r->rtt_ms, 150.0, 1e-9);
  EXPECT_NEAR(r->window_s, 1.08, 1e-9);  // from the first arrival
  EXPECT_FALSE(r->keyframe_request);
  // The next window starts empty.
  const auto r2 = m.report(2.2, -1.0, false);
  ASSERT_TRUE(r2);
  EXPECT_EQ(r2->seq, 2u);
  EXPECT_EQ(r2->frames_received, 0u);
  EXPECT_LT(r2->delay_p50_ms, 0.0);
  EXPECT_LT(r2->rtt_ms, 0.0);
}

TEST(LinkMeter, AKeyframeRequestGoesAtOnce) {
  LinkMeter m(1.0);
  m.onFrame(5, 100, 0.0, 0.0, std::nullopt);
  EXPECT_FALSE(m.report(0.1, 0.0, false));
  const auto r = m.report(0.1, 0.0, true);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->keyframe_request);
  EXPECT_EQ(r->frames_received, 1u);
  EXPECT_LT(r->delay_p50_ms, 0.0) << "no offset known: no delay";
}

TEST(LinkMeter, AnImplausibleOffsetGivesNoDelay) {
  LinkMeter m(1.0);
  m.onFrame(1, 100, 50.0, 10.0, 0.0);  // arrived 40 s before it was captured
  const auto r = m.report(11.5, 0.1, false);
  ASSERT_TRUE(r);
  EXPECT_LT(r->delay_p50_ms, 0.0);
}

}  // namespace
}  // namespace clickgo::transport
