/// @file test_video_adapter.cpp
/// @brief The video adapter: bitrate, then frame rate, then resolution, from link reports.

#include <gtest/gtest.h>

#include "clickgo/service/video_adapter.hpp"

namespace clickgo::service {
namespace {

/// Sends `fps` frames a second for one second and reports what a console got of them.
class Link {
 public:
  explicit Link(VideoAdapter& a) : adapter_(a) {}
  LinkJudgement second(double delivered_fraction, double delay_ms, double kbps) {
    const std::uint64_t first = next_id_;
    const double fps = adapter_.plan(t_).frame_rate_hz;
    const int n = static_cast<int>(fps);
    for (int i = 0; i < n; ++i) {
      adapter_.sent(next_id_++, t_ + i / fps);
    }
    t_ += 1.0;
    transport::LinkReport r;
    r.window_s = 1.0;
    r.first_frame_id = first;
    r.last_frame_id = next_id_ - 1;
    r.frames_received = static_cast<std::uint32_t>(delivered_fraction * n + 0.5);
    r.bytes_received = static_cast<std::uint64_t>(kbps * 1000.0 / 8.0);
    r.delay_p50_ms = delay_ms;
    return adapter_.report("console", r, t_);
  }
  double now() const { return t_; }

 private:
  VideoAdapter& adapter_;
  std::uint64_t next_id_ = 1;
  double t_ = 0.0;
};

VideoAdapterSettings settings(int target_kbps) {
  VideoAdapterSettings s;
  s.target_kbps = target_kbps;
  return s;
}

TEST(VideoAdapter, AClearLinkKeepsFullQuality) {
  VideoAdapter a(settings(1000));
  Link link(a);
  for (int i = 0; i < 10; ++i) {
    const auto j = link.second(1.0, 80.0, 1000.0);
    EXPECT_TRUE(j.clear);
  }
  const VideoPlan p = a.plan(link.now());
  EXPECT_EQ(p.bitrate_kbps, 1000);
  EXPECT_EQ(p.frame_rate_hz, 30.0);
  EXPECT_EQ(p.scale, 1.0);
  EXPECT_TRUE(p.reason.empty());
}

TEST(VideoAdapter, TwoPercentRandomLossIsNotCongestion) {
  VideoAdapter a(settings(1000));
  Link link(a);
  for (int i = 0; i < 10; ++i) {
    const auto j = link.second(0.97, 80.0, 970.0);
    EXPECT_FALSE(j.congested);
    EXPECT_NEAR(j.loss, 0.033, 0.01);
  }
  EXPECT_EQ(a.plan(link.now()).bitrate_kbps, 1000);
}

TEST(VideoAdapter, LossCutsTheBitrateThenTheFrameRateThenTheResolution) {
  VideoAdapter a(settings(1000));
  Link link(a);
  const auto j = link.second(0.7, 80.0, 700.0);
  EXPECT_TRUE(j.congested);
  VideoPlan p = a.plan(link.now());
  EXPECT_LE(p.bitrate_kbps, 700);
  EXPECT_EQ(p.frame_rate_hz, 30.0);
  EXPECT_EQ(p.reason, "loss 30 %");
  double last_fps = p.frame_rate_hz;
  for (int i = 0; i < 12; ++i) {
    link.second(0.5, 80.0, 0.5 * a.plan(link.now()).bitrate_kbps);
    p = a.plan(link.now());
    EXPECT_LE(p.frame_rate_hz, last_fps) << "the frame rate only goes down";
    last_fps = p.frame_rate_hz;
  }
  EXPECT_EQ(p.bitrate_kbps, 100) << "never below the minimum";
  EXPECT_EQ(p.frame_rate_hz, 10.0);
  EXPECT_EQ(p.scale, 0.5);
}

TEST(VideoAdapter, AGrowingDelayIsCongestion) {
  VideoAdapter a(settings(1000));
  Link link(a);
  link.second(1.0, 80.0, 1000.0);  // the lowest delay seen
  const auto j = link.second(1.0, 300.0, 1000.0);
  EXPECT_TRUE(j.congested);
  EXPECT_NEAR(j.queue_ms, 220.0, 1e-9);
  EXPECT_EQ(a.plan(link.now()).reason, "delay +220 ms");
  EXPECT_LE(a.plan(link.now()).bitrate_kbps, 700);
}

TEST(VideoAdapter, ItComesBackWhenTheLinkClears) {
  VideoAdapter a(settings(1000));
  Link link(a);
  for (int i = 0; i < 8; ++i) {
    link.second(0.5, 80.0, 100.0);
  }
  ASSERT_LT(a.plan(link.now()).frame_rate_hz, 30.0);
  for (int i = 0; i < 40; ++i) {
    link.second(1.0, 80.0, a.plan(link.now()).bitrate_kbps);
  }
  const VideoPlan p = a.plan(link.now());
  EXPECT_EQ(p.bitrate_kbps, 1000);
  EXPECT_EQ(p.frame_rate_hz, 30.0);
  EXPECT_EQ(p.scale, 1.0);
  EXPECT_TRUE(p.reason.empty());
}

TEST(VideoAdapter, AWindowWithNothingReceivedIsCongestion) {
  VideoAdapter a(settings(1000));
  Link link(a);
  const auto j = link.second(0.0, -1.0, 0.0);
  EXPECT_TRUE(j.congested);
  EXPECT_EQ(a.plan(link.now()).reason, "nothing arrived");
}

TEST(VideoAdapter, ASilentConsoleIsForgottenAndTheTargetRestored) {
  VideoAdapter a(settings(1000));
  Link link(a);
  for (int i = 0; i < 4; ++i) {
    link.second(0.5, 80.0, 300.0);
  }
  ASSERT_LT(a.plan(link.now()).bitrate_kbps, 500);
  EXPECT_EQ(a.plan(link.now() + 6.0).bitrate_kbps, 1000);
}

TEST(VideoAdapter, BadSettingsAreRefused) {
  VideoAdapterSettings s;
  s.target_kbps = 50;
  EXPECT_THROW(VideoAdapter{s}, std::invalid_argument);
  s = {};
  s.max_fps = 0.0;
  EXPECT_THROW(VideoAdapter{s}, std::invalid_argument);
}

}  // namespace
}  // namespace clickgo::service
