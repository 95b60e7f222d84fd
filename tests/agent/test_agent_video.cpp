// The agent's video over DDS with --video h264: the stream of the contract (one Annex B access
// unit a sample, keyframe exactly on IDR, an IDR every second and at once on request), that a
// decoder reads from its first keyframe, and the link reports that fit it to the link.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "agent_test_util.hpp"
#include "clickgo/service/agent_service.hpp"
#include "clickgo/service/console_client.hpp"
#include "clickgo/video/annexb.hpp"
#include "clickgo/video/decoder.hpp"

namespace clickgo::service {
namespace {

/// test::waitUntil returns the time waited, or a negative number on timeout.
bool until(const std::function<bool()>& pred, double timeout_s) {
  return test::waitUntil(pred, timeout_s) >= 0.0;
}

/// Every sample the client receives, in order.
class Recorder {
 public:
  void add(const transport::VideoFrame& f) {
    std::lock_guard<std::mutex> lock(mutex_);
    frames_.push_back({f, test::steadyNow()});
  }
  struct Got {
    transport::VideoFrame frame;
    double received_s;
  };
  std::vector<Got> frames() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return frames_;
  }
  void clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    frames_.clear();
  }

 private:
  mutable std::mutex mutex_;
  std::vector<Got> frames_;
};

class AgentVideo : public ::testing::Test {
 protected:
  void start(const std::string& encoding, int kbps) {
    options_ = test::agentOptions();
    options_.video_encoding = encoding;
    options_.video_kbps = kbps;
    agent_ = std::make_unique<AgentService>(options_, log_);
    agent_->start();
    ConsoleClientOptions c;
    c.domain_id = options_.domain_id;
    c.robot_id = options_.robot_id;
    c.loopback_only = true;
    client_ = std::make_unique<ConsoleClient>(c);
    client_->setFrameSink([this](const transport::VideoFrame& f) { recorder_.add(f); });
  }
  void TearDown() override {
    if (client_) {
      client_->setFrameSink({});
    }
    client_.reset();
    if (agent_) {
      agent_->stop();
    }
  }
  /// Waits until at least n frames were recorded.
  std::vector<Recorder::Got> frames(std::size_t n, double timeout_s = 20.0) {
    until([&] { return recorder_.frames().size() >= n; }, timeout_s);
    return recorder_.frames();
  }

  std::stringstream log_;
  AgentOptions options_;
  std::unique_ptr<AgentService> agent_;
  std::unique_ptr<ConsoleClient> client_;
  Recorder recorder_;
};

TEST_F(AgentVideo, H264IsOneAccessUnitASampleKeyframeExactlyOnIdrAndDecodes) {
  start("h264", 800);
  const auto got = frames(90);
  ASSERT_GE(got.size(), 90u) << log_.str();
  video::Decoder decoder;
  int decoded = 0, keyframes = 0;
  bool started = false;
  double last_idr_stamp = -1.0, longest_idr_gap_s = 0.0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const auto& f = got[i].frame;
    ASSERT_EQ(f.encoding, "h264");
    EXPECT_EQ(video::annexb::checkAccessUnit(f.data.data(), f.data.size()), "") << "frame " << i;
    EXPECT_EQ(f.keyframe, video::annexb::isIdr(f.data.data(), f.data.size())) << "frame " << i;
    if (f.keyframe) {
      ++keyframes;
      EXPECT_TRUE(video::annexb::hasSpsPps(f.data.data(), f.data.size()));
      if (last_idr_stamp >= 0.0) {
        longest_idr_gap_s = std::max(longest_idr_gap_s, f.stamp_s - last_idr_stamp);
      }
      last_idr_stamp = f.stamp_s;
    }
    if (i > 0) {
      EXPECT_GT(f.seq, got[i - 1].frame.seq);
    }
    started = started || f.keyframe;
    std::string why;
    const auto bgr = decoder.decode(video::Encoding::h264, f.data, &why);
    if (started) {
      EXPECT_TRUE(bgr.has_value()) << "frame " << i << ": " << why;
      decoded += bgr ? 1 : 0;
      if (bgr) {
        EXPECT_EQ(bgr->cols, f.width_px);
        EXPECT_EQ(bgr->rows, f.height_px);
      }
    }
  }
  EXPECT_GE(keyframes, 2);
  EXPECT_LE(longest_idr_gap_s, 1.0 + 0.05) << "an IDR at least every second";
  EXPECT_GT(decoded, 60);
  // A console that joins has a keyframe within a second, without asking.
  ASSERT_TRUE(started);
  std::size_t first_key = 0;
  while (!got[first_key].frame.keyframe) {
    ++first_key;
  }
  EXPECT_LE(got[first_key].frame.stamp_s - got[0].frame.stamp_s, 1.0 + 0.05);
}

TEST_F(AgentVideo, AKeyframeRequestGivesAnIdrBeforeThePeriod) {
  start("h264", 800);
  // Right after an IDR, ask for another: it comes well before the next periodic one.
  ASSERT_TRUE(until(
      [&] {
        const auto f = recorder_.frames();
        return !f.empty() && f.back().frame.keyframe;
      },
      10.0));
  const double idr_stamp = recorder_.frames().back().frame.stamp_s;
  transport::LinkReport r;
  r.keyframe_request = true;
  client_->sendLinkReport(r);
  double next_idr_stamp = -1.0;
  ASSERT_TRUE(until(
      [&] {
        for (const auto& g : recorder_.frames()) {
          if (g.frame.keyframe && g.frame.stamp_s > idr_stamp) {
            next_idr_stamp = g.frame.stamp_s;
            return true;
          }
        }
        return false;
      },
      5.0));
  EXPECT_LT(next_idr_stamp - idr_stamp, 0.7) << "the periodic IDR would be 1 s after";
}

TEST_F(AgentVideo, ReportsOfALossyLinkLowerTheRateAndTheFramesSaySo) {
  start("h264", 1000);
  ASSERT_GE(frames(30).size(), 30u);
  // Three windows in which only a third of the frames arrive.
  for (int k = 0; k < 3; ++k) {
    recorder_.clear();
    const auto window = frames(20, 5.0);
    ASSERT_GE(window.size(), 20u);
    transport::LinkReport r;
    r.window_s = window.back().received_s - window.front().received_s;
    r.first_frame_id = window.front().frame.frame_id;
    r.last_frame_id = window.back().frame.frame_id;
    r.frames_received = static_cast<std::uint32_t>(window.size() / 3);
    r.seq = static_cast<std::uint64_t>(k + 1);
    client_->sendLinkReport(r);
    until([] { return false; }, 0.3);
  }
  recorder_.clear();
  const auto after = frames(10, 5.0);
  ASSERT_FALSE(after.empty());
  const std::string note = after.back().frame.video_note;
  EXPECT_NE(note.find("loss"), std::string::npos) << "'" << note << "'";
  EXPECT_NE(note.find("kbit/s"), std::string::npos) << "'" << note << "'";
  // Three cuts of 30 %: about a third of the target; the frame rate follows.
  const int kbps = std::stoi(note);
  EXPECT_LE(kbps, 400);
  EXPECT_GE(kbps, 100);
  EXPECT_NE(note.find("20 fps"), std::string::npos) << note;
  // The console goes quiet: after 5 s the agent goes back to the target.
  ASSERT_TRUE(until(
      [&] {
        const auto f = recorder_.frames();
        return !f.empty() && f.back().frame.video_note.empty();
      },
      10.0));
}

TEST_F(AgentVideo, JpegFramesSayJpegAndAreKeyframes) {
  start("jpeg", 1000);
  const auto got = frames(5);
  ASSERT_GE(got.size(), 5u);
  for (const auto& g : got) {
    EXPECT_EQ(g.frame.encoding, "jpeg");
    EXPECT_TRUE(g.frame.keyframe);
    ASSERT_GT(g.frame.data.size(), 2u);
    EXPECT_EQ(g.frame.data[0], 0xFF);
    EXPECT_EQ(g.frame.data[1], 0xD8);
  }
}

}  // namespace
}  // namespace clickgo::service
