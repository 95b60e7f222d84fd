/// @file encoder.cpp
/// @brief Encoding names, settings checks, the shared encoder base and the JPEG encoder.

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "encoder_base.hpp"

namespace clickgo::video {

const char* encodingName(Encoding encoding) {
  return encoding == Encoding::h264 ? "h264" : "jpeg";
}

std::optional<Encoding> parseEncoding(std::string_view name) {
  if (name == "jpeg") {
    return Encoding::jpeg;
  }
  if (name == "h264") {
    return Encoding::h264;
  }
  return std::nullopt;
}

namespace {

template <typename T>
void checkRange(const char* name, T value, T lo, T hi, bool open_lo = false) {
  const bool ok = (open_lo ? value > lo : value >= lo) && value <= hi;  // false for NaN
  if (!ok) {
    std::ostringstream s;
    s << "EncoderSettings: " << name << " = " << value << " is outside " << (open_lo ? "(" : "[")
      << lo << ", " << hi << "]";
    throw std::invalid_argument(s.str());
  }
}

std::string matTypeName(int type) {
  static const char* const kDepths[] = {"8U", "8S", "16U", "16S", "32S", "32F", "64F", "16F"};
  return std::string("CV_") + kDepths[CV_MAT_DEPTH(type)] + "C" + std::to_string(CV_MAT_CN(type));
}

}  // namespace

void validateSettings(const EncoderSettings& s) {
  if (s.encoding != Encoding::jpeg && s.encoding != Encoding::h264) {
    throw std::invalid_argument("EncoderSettings: encoding is neither jpeg nor h264");
  }
  checkRange("jpeg_quality", s.jpeg_quality, 1, 100);
  checkRange("bitrate_kbps", s.bitrate_kbps, kMinBitrate_kbps, kMaxBitrate_kbps);
  checkRange("frame_rate_hz", s.frame_rate_hz, kMinFrameRate_hz, kMaxFrameRate_hz);
  checkRange("keyframe_interval_s", s.keyframe_interval_s, 0.0, kMaxKeyframeInterval_s, true);
  checkRange("scale", s.scale, 0.0, 1.0, true);
}

namespace detail {

std::string checkFrame(const cv::Mat& bgr, double stamp_s) {
  if (bgr.empty()) {
    return "empty frame";
  }
  if (bgr.dims != 2) {
    return "expected a 2-D image, got " + std::to_string(bgr.dims) + " dimensions";
  }
  if (bgr.type() != CV_8UC3) {
    return "expected a CV_8UC3 (BGR) image, got " + matTypeName(bgr.type());
  }
  if (bgr.cols > kMaxWidth_px || bgr.rows > kMaxHeight_px) {
    return "frame " + std::to_string(bgr.cols) + " x " + std::to_string(bgr.rows) +
           " is larger than " + std::to_string(kMaxWidth_px) + " x " +
           std::to_string(kMaxHeight_px);
  }
  if (!std::isfinite(stamp_s)) {
    return "stamp_s is not finite";
  }
  return "";
}

cv::Size outputSize(const cv::Size& input, double scale, bool even_sizes) {
  int w = input.width;
  int h = input.height;
  if (scale != 1.0) {
    w = static_cast<int>(std::lround(input.width * scale));
    h = static_cast<int>(std::lround(input.height * scale));
  }
  if (even_sizes) {
    w &= ~1;
    h &= ~1;
  }
  return {std::max(w, 1), std::max(h, 1)};
}

cv::Mat fitFrame(const cv::Mat& bgr, const cv::Size& size, cv::Mat& scratch) {
  if (bgr.size() == size) {
    return bgr;
  }
  if (size.width <= bgr.cols && size.height <= bgr.rows && bgr.cols - size.width <= 1 &&
      bgr.rows - size.height <= 1) {
    return bgr(cv::Rect(0, 0, size.width, size.height));  // the odd last column / row
  }
  cv::resize(bgr, scratch, size, 0.0, 0.0, cv::INTER_AREA);
  return scratch;
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

EncoderBase::EncoderBase(const EncoderSettings& settings)
    : encoding_(settings.encoding), settings_(settings) {
  validateSettings(settings);
}

void EncoderBase::requestKeyframe() {
  std::lock_guard<std::mutex> lock(mutex_);
  keyframe_requested_ = true;
}

void EncoderBase::setBitrate(int bitrate_kbps) {
  checkRange("bitrate_kbps", bitrate_kbps, kMinBitrate_kbps, kMaxBitrate_kbps);
  std::lock_guard<std::mutex> lock(mutex_);
  settings_.bitrate_kbps = bitrate_kbps;
}

void EncoderBase::setFrameRate(double frame_rate_hz) {
  checkRange("frame_rate_hz", frame_rate_hz, kMinFrameRate_hz, kMaxFrameRate_hz);
  std::lock_guard<std::mutex> lock(mutex_);
  settings_.frame_rate_hz = frame_rate_hz;
}

void EncoderBase::setScale(double scale) {
  checkRange("scale", scale, 0.0, 1.0, true);
  std::lock_guard<std::mutex> lock(mutex_);
  settings_.scale = scale;
}

EncoderSettings EncoderBase::settings() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return settings_;
}

EncoderSettings EncoderBase::takeSettings(bool* keyframe_requested) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (keyframe_requested != nullptr) {
    *keyframe_requested = keyframe_requested_;
  }
  keyframe_requested_ = false;
  return settings_;
}

}  // namespace detail

namespace {

/// Every picture a JPEG file, every picture a keyframe.
class JpegEncoder final : public detail::EncoderBase {
 public:
  explicit JpegEncoder(const EncoderSettings& settings) : EncoderBase(settings) {}

  EncodedPicture encode(const cv::Mat& bgr, double stamp_s) override {
    const auto start = std::chrono::steady_clock::now();
    EncodedPicture out;
    out.encoding = Encoding::jpeg;
    out.stamp_s = stamp_s;
    out.error = detail::checkFrame(bgr, stamp_s);
    const EncoderSettings s = takeSettings(nullptr);
    if (out.error.empty()) {
      try {
        const cv::Mat frame =
            detail::fitFrame(bgr, detail::outputSize(bgr.size(), s.scale, false), scaled_);
        if (!cv::imencode(".jpg", frame, out.bytes, {cv::IMWRITE_JPEG_QUALITY, s.jpeg_quality})) {
          out.error = "OpenCV could not encode the JPEG";
        } else {
          out.keyframe = true;
          out.width_px = frame.cols;
          out.height_px = frame.rows;
        }
      } catch (const cv::Exception& e) {
        out.error = std::string("OpenCV: ") + e.what();
      }
    }
    if (!out.error.empty()) {
      out.bytes.clear();
    }
    out.encode_time_s = detail::secondsSince(start);
    return out;
  }

 private:
  cv::Mat scaled_;
};

}  // namespace

std::unique_ptr<Encoder> makeEncoder(const EncoderSettings& settings) {
  validateSettings(settings);
  if (settings.encoding == Encoding::h264) {
    return detail::makeH264Encoder(settings);
  }
  return std::make_unique<JpegEncoder>(settings);
}

}  // namespace clickgo::video
