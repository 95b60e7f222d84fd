#pragma once
/// @file video_encoder.hpp
/// @brief Internal: the agent's video thread. The control thread hands it the newest frame
/// (an older one not yet encoded is replaced: a late frame is worthless); it encodes it (JPEG
/// or H.264, clickgo::video) and writes clickgo/video. The consoles' link reports reach it
/// from the control thread: keyframe requests, and the VideoAdapter's plan (bitrate, frame
/// rate, resolution) that fits the stream to the worst console's link.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include "clickgo/agent/clock.hpp"
#include "clickgo/service/video_adapter.hpp"
#include "clickgo/transport/messages.hpp"
#include "clickgo/transport/node.hpp"
#include "clickgo/video/encoder.hpp"

namespace clickgo::service::detail {

struct VideoStreamSettings {
  std::string encoding = "jpeg";  ///< jpeg | h264
  int jpeg_quality = 80;
  int bitrate_kbps = 1000;  ///< H.264 target (the adapter's ceiling)
  double max_fps = 30.0;    ///< the camera's rate
};

class VideoEncoder {
 public:
  /// Throws std::invalid_argument on a bad setting (named).
  VideoEncoder(transport::Writer<transport::VideoFrame>& writer,
               const VideoStreamSettings& settings, const agent::Clock& steady);
  ~VideoEncoder();  ///< stop()
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  void start();
  void stop();  ///< joins the thread; idempotent
  /// @brief The frame to send next (metadata filled, data empty) and its picture.
  void submit(transport::VideoFrame meta, cv::Mat bgr);
  /// @brief A console's link report (any thread). `console`: its participant.
  void onLinkReport(const std::string& console, const transport::LinkReport& report);

  std::uint64_t framesPublished() const { return frames_.load(); }
  std::uint64_t bytesPublished() const { return bytes_.load(); }
  std::uint64_t keyframesPublished() const { return keyframes_.load(); }
  VideoPlan plan() const;

 private:
  void loop();
  /// Applies a changed plan to the encoder (video thread).
  void follow(const VideoPlan& plan);

  transport::Writer<transport::VideoFrame>& writer_;
  const agent::Clock& steady_;
  const std::string encoding_;
  std::unique_ptr<video::Encoder> encoder_;
  mutable std::mutex adapter_mutex_;
  mutable VideoAdapter adapter_;           ///< guarded by adapter_mutex_
  VideoPlan applied_;                      ///< video thread only
  double last_stamp_s_ = -1e9;             ///< of the last frame sent (video thread)
  double last_keyframe_request_s_ = -1e9;  ///< guarded by adapter_mutex_
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<std::pair<transport::VideoFrame, cv::Mat>> pending_;
  std::atomic<bool> running_{false};
  std::thread thread_;
  std::atomic<std::uint64_t> frames_{0}, bytes_{0}, keyframes_{0}, failures_{0};
};

}  // namespace clickgo::service::detail
