#pragma once
/// @file video_adapter.hpp
/// @brief Fits the video to the link from the consoles' link reports: bitrate first, then
/// frame rate, and last resolution; and back up when the link has room again.
///
/// Each report says what one console received over about a second (frames, bytes, the
/// delay from capture to arrival). The agent knows what it sent, so it computes the loss of
/// that window itself. Congestion is loss above `loss_congested` or a delay that grew more
/// than `queue_congested_ms` over the lowest delay seen (a queue building up in front of a
/// bandwidth cap). A link with a little random loss (a few percent) is not congested: the
/// adapter does not cut the bitrate for it. With several consoles the worst one rules.

#include <cstdint>
#include <deque>
#include <map>
#include <string>

#include "clickgo/transport/messages.hpp"

namespace clickgo::service {

struct VideoAdapterSettings {
  int target_kbps = 1000;             ///< --video-kbps: the most the adapter asks for
  int min_kbps = 100;                 ///< never below
  double max_fps = 30.0;              ///< the camera's rate
  double loss_congested = 0.08;       ///< loss fraction that means congestion
  double loss_clear = 0.05;           ///< below this (and no queue) the link has room
  double queue_congested_ms = 150.0;  ///< delay growth over the lowest seen
  double queue_clear_ms = 60.0;
  double decrease_factor = 0.7;   ///< multiplicative decrease on congestion
  double increase_factor = 1.1;   ///< per clear report, up to target_kbps
  double report_timeout_s = 5.0;  ///< a console silent this long no longer counts
};

/// What the encoder should do now.
struct VideoPlan {
  int bitrate_kbps = 1000;
  double frame_rate_hz = 30.0;
  double scale = 1.0;  ///< of the camera's resolution: 1 or 0.5
  std::string reason;  ///< empty at full quality, else why ("loss 12 %", "delay +210 ms")
  bool operator==(const VideoPlan& o) const {
    return bitrate_kbps == o.bitrate_kbps && frame_rate_hz == o.frame_rate_hz && scale == o.scale &&
           reason == o.reason;
  }
  bool operator!=(const VideoPlan& o) const { return !(*this == o); }
};

/// One console's window as the agent judged it.
struct LinkJudgement {
  double loss = 0.0;           ///< fraction of the frames sent in the window not received
  double queue_ms = 0.0;       ///< delay over the lowest delay seen from that console
  double received_kbps = 0.0;  ///< what arrived
  bool congested = false;
  bool clear = false;
};

class VideoAdapter {
 public:
  explicit VideoAdapter(VideoAdapterSettings settings);

  /// @brief A picture went out (its frame id). Kept for 10 s.
  void sent(std::uint64_t frame_id, double now_s);
  /// @brief A console's report (`console` tells consoles apart: the writer's participant).
  /// Returns the judgement of that window.
  LinkJudgement report(const std::string& console, const transport::LinkReport& r, double now_s);
  /// @brief The plan now (forgets consoles silent for report_timeout_s).
  VideoPlan plan(double now_s);
  const VideoAdapterSettings& settings() const { return settings_; }

 private:
  struct Console {
    double last_report_s = 0.0;
    double min_delay_ms = -1.0;
  };
  /// Frame rate and scale for the bitrate (steps with hysteresis, see the .cpp).
  void shape();

  VideoAdapterSettings settings_;
  std::deque<std::pair<std::uint64_t, double>> sent_;  ///< frame id, send time
  std::map<std::string, Console> consoles_;
  VideoPlan plan_;
  double bitrate_kbps_;   ///< continuous value behind plan_.bitrate_kbps
  std::size_t step_ = 0;  ///< frame-rate / resolution step
};

}  // namespace clickgo::service
