#include "video_encoder.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>

namespace clickgo::service::detail {

namespace {

/// Keyframe requests closer than this are one request (a console that lost a picture asks
/// once per report; several consoles asking at once need one IDR).
constexpr double kKeyframeRequestGap_s = 0.25;

video::EncoderSettings encoderSettings(const VideoStreamSettings& s) {
  const auto encoding = video::parseEncoding(s.encoding);
  if (!encoding) {
    throw std::invalid_argument("video encoding '" + s.encoding + "': use jpeg or h264");
  }
  video::EncoderSettings e;
  e.encoding = *encoding;
  e.jpeg_quality = s.jpeg_quality;
  e.bitrate_kbps = s.bitrate_kbps;
  e.frame_rate_hz = s.max_fps;
  e.keyframe_interval_s = 1.0;  // a console that joins decodes within a second
  return e;
}

VideoAdapterSettings adapterSettings(const VideoStreamSettings& s) {
  VideoAdapterSettings a;
  a.target_kbps = s.bitrate_kbps;
  a.min_kbps = std::min(100, s.bitrate_kbps);
  a.max_fps = s.max_fps;
  return a;
}

/// Empty at full quality, else "450 kbit/s, 20 fps, 640x480: loss 12 %".
std::string note(const VideoPlan& plan, const video::EncodedPicture& pic) {
  if (plan.reason.empty()) {
    return {};
  }
  char text[96];
  if (pic.encoding == video::Encoding::h264) {
    std::snprintf(text, sizeof text, "%d kbit/s, %g fps, %dx%d: %s", plan.bitrate_kbps,
                  plan.frame_rate_hz, pic.width_px, pic.height_px, plan.reason.c_str());
  } else {  // JPEG has no bitrate to set: frame rate and size only
    std::snprintf(text, sizeof text, "%g fps, %dx%d: %s", plan.frame_rate_hz, pic.width_px,
                  pic.height_px, plan.reason.c_str());
  }
  return text;
}

}  // namespace

VideoEncoder::VideoEncoder(transport::Writer<transport::VideoFrame>& writer,
                           const VideoStreamSettings& settings, const agent::Clock& steady)
    : writer_(writer),
      steady_(steady),
      encoding_(settings.encoding),
      encoder_(video::makeEncoder(encoderSettings(settings))),
      adapter_(adapterSettings(settings)) {
  applied_ = adapter_.plan(steady_.now_s());
}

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

void VideoEncoder::onLinkReport(const std::string& console, const transport::LinkReport& report) {
  const double now = steady_.now_s();
  std::lock_guard<std::mutex> lock(adapter_mutex_);
  adapter_.report(console, report, now);
  if (report.keyframe_request && now - last_keyframe_request_s_ >= kKeyframeRequestGap_s) {
    last_keyframe_request_s_ = now;
    encoder_->requestKeyframe();  // thread-safe: takes effect at the next encode()
  }
}

VideoPlan VideoEncoder::plan() const {
  std::lock_guard<std::mutex> lock(adapter_mutex_);
  return adapter_.plan(steady_.now_s());
}

void VideoEncoder::follow(const VideoPlan& plan) {
  if (plan == applied_) {
    return;
  }
  try {
    encoder_->setBitrate(
        std::clamp(plan.bitrate_kbps, video::kMinBitrate_kbps, video::kMaxBitrate_kbps));
    encoder_->setFrameRate(
        std::clamp(plan.frame_rate_hz, video::kMinFrameRate_hz, video::kMaxFrameRate_hz));
    encoder_->setScale(plan.scale);
  } catch (const std::invalid_argument& e) {
    spdlog::warn("video: cannot follow the link plan: {}", e.what());
  }
  spdlog::info("video: {} {} kbit/s, {} fps, scale {}{}{}", encoding_, plan.bitrate_kbps,
               plan.frame_rate_hz, plan.scale, plan.reason.empty() ? "" : " — ", plan.reason);
  applied_ = plan;
}

void VideoEncoder::loop() {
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
    const VideoPlan plan = this->plan();
    follow(plan);
    auto& [meta, bgr] = *job;
    // The plan's frame rate, by the capture stamps (a little early is on time: the camera's
    // own period jitters).
    if (meta.stamp_s < last_stamp_s_ + 0.9 / plan.frame_rate_hz && meta.stamp_s >= last_stamp_s_) {
      continue;
    }
    const video::EncodedPicture pic = encoder_->encode(bgr, meta.stamp_s);
    if (!pic.ok()) {
      if (failures_.fetch_add(1) % 100 == 0) {  // said, not flooded
        spdlog::warn("video: frame {} not encoded: {}", meta.frame_id,
                     pic.skipped ? "the encoder skipped it" : pic.error);
      }
      continue;
    }
    last_stamp_s_ = meta.stamp_s;
    meta.encoding = encoding_;
    meta.keyframe = pic.keyframe;
    meta.data = pic.bytes;
    meta.video_note = note(plan, pic);
    // width_px / height_px stay the camera's: clicks are in its pixels; a console shows a
    // smaller picture scaled up to that size.
    if (meta.width_px <= 0 || meta.height_px <= 0) {
      meta.width_px = bgr.cols;
      meta.height_px = bgr.rows;
    }
    meta.seq = frames_.load() + 1;
    if (writer_.write(meta)) {
      frames_.fetch_add(1);
      bytes_.fetch_add(pic.bytes.size());
      keyframes_.fetch_add(pic.keyframe ? 1 : 0);
      std::lock_guard<std::mutex> lock(adapter_mutex_);
      adapter_.sent(meta.frame_id, steady_.now_s());
    }
  }
}

}  // namespace clickgo::service::detail
