#include "video_encoder.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <opencv2/imgcodecs.hpp>
#include <vector>

namespace clickgo::service::detail {

VideoEncoder::VideoEncoder(transport::Writer<transport::VideoFrame>& writer, int jpeg_quality)
    : writer_(writer), quality_(std::clamp(jpeg_quality, 10, 100)) {}

VideoEncoder::~VideoEncoder() {
  stop();
}

void VideoEncoder::start() {
  if (running_.exchange(true)) {
    return;
  }
  thread_ = std::thread([this] { loop(); });
}

void VideoEncoder::stop() {
  running_.store(false);
  cv_.notify_all();
  if (thread_.joinable()) {
    thread_.join();
  }
}

void VideoEncoder::submit(transport::VideoFrame meta, cv::Mat bgr) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = std::make_pair(std::move(meta), std::move(bgr));
  }
  cv_.notify_one();
}

void VideoEncoder::loop() {
  const std::vector<int> params{cv::IMWRITE_JPEG_QUALITY, quality_};
  while (running_.load()) {
    std::optional<std::pair<transport::VideoFrame, cv::Mat>> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait_for(lock, std::chrono::milliseconds(100),
                   [this] { return pending_.has_value() || !running_.load(); });
      if (!pending_) {
        continue;
      }
      job.swap(pending_);
    }
    std::vector<unsigned char> buffer;
    try {
      if (job->second.empty() || !cv::imencode(".jpg", job->second, buffer, params)) {
        continue;
      }
    } catch (const cv::Exception& e) {
      spdlog::warn("JPEG encoding failed: {}", e.what());
      continue;
    }
    job->first.data.assign(buffer.begin(), buffer.end());
    if (writer_.write(job->first)) {
      frames_.fetch_add(1);
      bytes_.fetch_add(buffer.size());
    }
  }
}

}  // namespace clickgo::service::detail
