#pragma once
/// @file video_encoder.hpp
/// @brief Internal: the agent's video thread. The control thread hands it the newest frame
/// (an older one not yet encoded is replaced: a late frame is worthless); it encodes JPEG and
/// writes clickgo/video.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <opencv2/core.hpp>
#include <optional>
#include <thread>
#include <utility>

#include "clickgo/transport/messages.hpp"
#include "clickgo/transport/node.hpp"

namespace clickgo::service::detail {

class VideoEncoder {
 public:
  VideoEncoder(transport::Writer<transport::VideoFrame>& writer, int jpeg_quality);
  ~VideoEncoder();  ///< stop()
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  void start();
  void stop();  ///< joins the thread; idempotent
  /// @brief The frame to send next (metadata filled, jpeg empty) and its picture.
  void submit(transport::VideoFrame meta, cv::Mat bgr);
  std::uint64_t framesPublished() const { return frames_.load(); }
  std::uint64_t bytesPublished() const { return bytes_.load(); }

 private:
  void loop();
  transport::Writer<transport::VideoFrame>& writer_;
  int quality_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<std::pair<transport::VideoFrame, cv::Mat>> pending_;
  std::atomic<bool> running_{false};
  std::thread thread_;
  std::atomic<std::uint64_t> frames_{0}, bytes_{0};
};

}  // namespace clickgo::service::detail
