#pragma once
/// @file encoder_base.hpp
/// @brief What the JPEG and H.264 encoders share: the settings behind a mutex (the setters
/// may be called from any thread), frame checks and the output size.

#include <chrono>
#include <mutex>
#include <string>

#include "clickgo/video/encoder.hpp"

namespace clickgo::video::detail {

/// @brief Why a frame cannot be encoded ("" if it can).
std::string checkFrame(const cv::Mat& bgr, double stamp_s);

/// @brief Output size of an input size at a scale (at least 1 x 1); even_sizes rounds down
/// to even numbers (H.264 4:2:0).
cv::Size outputSize(const cv::Size& input, double scale, bool even_sizes);

/// @brief Resizes (INTER_AREA) or crops (to the top-left size) the frame to size; returns the
/// frame itself when it already has that size.
cv::Mat fitFrame(const cv::Mat& bgr, const cv::Size& size, cv::Mat& scratch);

/// @brief Seconds since start on the steady clock.
double secondsSince(std::chrono::steady_clock::time_point start);

/// @brief The settings and the keyframe request, shared between the encoding thread and the
/// setters' threads.
class EncoderBase : public Encoder {
 public:
  explicit EncoderBase(const EncoderSettings& settings);

  void requestKeyframe() override;
  void setBitrate(int bitrate_kbps) override;
  void setFrameRate(double frame_rate_hz) override;
  void setScale(double scale) override;
  EncoderSettings settings() const override;
  Encoding encoding() const override { return encoding_; }

 protected:
  /// @brief The settings now; clears the keyframe request and tells whether there was one.
  EncoderSettings takeSettings(bool* keyframe_requested);

 private:
  const Encoding encoding_;
  mutable std::mutex mutex_;
  EncoderSettings settings_;
  bool keyframe_requested_ = false;
};

/// @brief The H.264 encoder (h264_encoder.cpp); throws std::runtime_error if openh264 fails.
std::unique_ptr<Encoder> makeH264Encoder(const EncoderSettings& settings);

}  // namespace clickgo::video::detail
