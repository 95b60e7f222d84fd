#pragma once
/// @file video_pipeline.hpp
/// @brief The console's video path between the DDS thread and the GUI: samples queued in
/// arrival order, decoded (JPEG or H.264, clickgo::video) on the bridge's thread, measured
/// for the link reports, and a keyframe asked for when H.264 cannot be decoded.
///
/// JPEG pictures stand alone, so only the newest queued one is decoded. H.264 pictures
/// depend on the ones before, so every queued one is decoded in order and only the last is
/// shown. A lost sample (a gap in VideoFrame::seq), an undecodable picture or a decoder that
/// waits for a keyframe (a console that just joined) asks the agent for a keyframe in the
/// next link report, at most every kKeyframeRequestGap_s.
///
/// push() is called on DDS threads; decode() and report() on the bridge's thread.

#include <QImage>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>

#include "clickgo/console/shown_frame.hpp"
#include "clickgo/transport/link_meter.hpp"
#include "clickgo/video/decoder.hpp"

namespace clickgo::console {

class VideoPipeline {
 public:
  static constexpr std::size_t kQueued = 90;  ///< H.264 samples held; beyond: lost, ask a keyframe
  static constexpr double kKeyframeRequestGap_s = 0.5;

  /// @brief A sample arrived at now_s (console clock); offset_s: robot clock minus console
  /// clock when known. Returns true when a decode() should be scheduled (none pending).
  bool push(const transport::VideoFrame& f, double now_s, std::optional<double> offset_s);
  /// @brief Decodes what is queued; the picture to show (the newest that decoded), scaled to
  /// the frame's width_px x height_px (the camera's pixels, which clicks are in) if the agent
  /// sent it smaller. *error: why the last failing picture failed (empty if none did).
  std::optional<ShownFrame> decode(double now_s, std::string* error);
  /// @brief The link report due now (about once a second, at once for a keyframe request).
  std::optional<transport::LinkReport> report(double now_s, double rtt_s);
  /// @brief Forgets the stream (another robot): waits for a keyframe again. Bridge thread.
  void reset();

  struct Counters {
    std::uint64_t received = 0;
    std::uint64_t lost = 0;  ///< gaps in seq
    std::uint64_t decoded = 0;
    std::uint64_t undecodable = 0;
    std::uint64_t keyframe_requests = 0;
  };
  Counters counters() const;

 private:
  struct Queued {
    transport::VideoFrame frame;
    double receive_s;
    bool after_gap;  ///< H.264 after a lost sample: the decoder starts again at an IDR
  };
  mutable std::mutex mutex_;  ///< guards the queue, the meter and the counters
  std::deque<Queued> queue_;
  bool decode_posted_ = false;
  /// The H.264 decoder waits for a keyframe (nothing decoded yet, a lost sample, an
  /// undecodable picture): ask for one.
  bool want_keyframe_ = true;
  double last_request_s_ = -1e9;
  std::uint64_t last_seq_ = 0;
  transport::LinkMeter meter_;
  Counters counters_;
  video::Decoder decoder_;  ///< bridge thread only
};

}  // namespace clickgo::console
