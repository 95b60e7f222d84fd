/// @file camera.cpp
/// @brief Ros2Camera: CompressedImage (JPEG, PNG) or Image (rgb8, bgr8, mono8) in.

#include <condition_variable>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "clickgo/ros2/drivers.hpp"
#include "internal.hpp"
#include "sensor_msgsPubSubTypes.h"

namespace clickgo::ros2 {

namespace {
constexpr std::uint32_t kMaxSidePx = 16384;

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}
}  // namespace

namespace detail {
/// The newest sample not yet decoded, and the newest decoded frame not yet taken.
struct CameraState : StreamState {
  bool pending = false;  ///< all below guarded by mutex
  double stamp_s = 0.0;
  std::vector<std::uint8_t> data;
  std::string encoding;  ///< raw only
  std::uint32_t width = 0, height = 0, step = 0;
  std::uint64_t next_id = 1;
  int last_width = 0, last_height = 0;
  std::optional<agent::CameraFrame> ready;
  std::uint64_t decoded = 0;
  bool stopping = false;
  std::condition_variable wake;  ///< a sample is pending, or stopping
};
}  // namespace detail

CameraFormat parseCameraFormat(const std::string& word) {
  if (word == "auto" || word.empty()) {
    return CameraFormat::automatic;
  }
  if (word == "compressed") {
    return CameraFormat::compressed;
  }
  if (word == "raw") {
    return CameraFormat::raw;
  }
  throw Ros2Error("camera format '" + word + "' is not auto, compressed or raw");
}

Ros2Camera::Ros2Camera(Ros2Participant& participant, const std::string& topic, CameraFormat format)
    : state_(std::make_shared<detail::CameraState>()), format_(format) {
  namespace dds = eprosima::fastdds::dds;
  namespace sm = sensor_msgs::msg::dds_;
  if (format_ == CameraFormat::automatic) {
    format_ = endsWith(topic, "/compressed") || topic == "compressed" ? CameraFormat::compressed
                                                                      : CameraFormat::raw;
  }
  auto state = std::static_pointer_cast<detail::CameraState>(state_);
  const std::string name = participant.topicName(topic);
  if (format_ == CameraFormat::compressed) {
    image_ = detail::Endpoint::reader(
        participant.core(), name, dds::TypeSupport(new sm::CompressedImage_PubSubType()), false,
        true, [state, name](void* sample) {
          auto& m = *static_cast<sm::CompressedImage_*>(sample);
          if (m.data().empty()) {
            state->refuse(name, "empty: a compressed image without data");
            return;
          }
          const std::string fmt = m.format().to_string();
          if (fmt.find("compressedDepth") != std::string::npos) {
            state->refuse(name, "format: depth images ('" + fmt + "') are not supported");
            return;
          }
          std::lock_guard<std::mutex> lock(state->mutex);
          state->pending = true;
          state->stamp_s = detail::seconds(m.header().stamp());
          state->data.swap(m.data());
          state->rate.arrived();
          state->wake.notify_one();
        });
  } else {
    image_ = detail::Endpoint::reader(
        participant.core(), name, dds::TypeSupport(new sm::Image_PubSubType()), false, true,
        [state, name](void* sample) {
          auto& m = *static_cast<sm::Image_*>(sample);
          const std::string enc = m.encoding().to_string();
          if (enc != "rgb8" && enc != "bgr8" && enc != "mono8") {
            state->refuse(name, "encoding: '" + enc + "' is not supported (rgb8, bgr8, mono8)");
            return;
          }
          const std::uint64_t channels = enc == "mono8" ? 1 : 3;
          if (m.width() == 0 || m.height() == 0 || m.width() > kMaxSidePx ||
              m.height() > kMaxSidePx || m.step() < m.width() * channels ||
              m.data().size() < static_cast<std::uint64_t>(m.step()) * m.height()) {
            state->refuse(name, "size: " + std::to_string(m.width()) + "x" +
                                    std::to_string(m.height()) + " step " +
                                    std::to_string(m.step()) + " with " +
                                    std::to_string(m.data().size()) + " bytes");
            return;
          }
          std::lock_guard<std::mutex> lock(state->mutex);
          state->pending = true;
          state->stamp_s = detail::seconds(m.header().stamp());
          state->encoding = enc;
          state->width = m.width();
          state->height = m.height();
          state->step = m.step();
          state->data.swap(m.data());
          state->rate.arrived();
          state->wake.notify_one();
        });
  }
  decoder_ = std::thread([this] { decodeLoop(); });
}

Ros2Camera::~Ros2Camera() {
  auto& st = static_cast<detail::CameraState&>(*state_);
  {
    std::lock_guard<std::mutex> lock(st.mutex);
    st.stopping = true;
  }
  st.wake.notify_all();
  if (decoder_.joinable()) {
    decoder_.join();
  }
}

std::optional<agent::CameraFrame> Ros2Camera::takeFrame() {
  auto& st = static_cast<detail::CameraState&>(*state_);
  std::lock_guard<std::mutex> lock(st.mutex);
  std::optional<agent::CameraFrame> f;
  f.swap(st.ready);
  return f;
}

std::uint64_t Ros2Camera::decodedFrames() const {
  const auto& st = static_cast<const detail::CameraState&>(*state_);
  std::lock_guard<std::mutex> lock(st.mutex);
  return st.decoded;
}

void Ros2Camera::decodeLoop() {
  auto& st = static_cast<detail::CameraState&>(*state_);
  std::vector<std::uint8_t> data;
  for (;;) {
    std::string encoding;
    std::uint32_t width = 0, height = 0, step = 0;
    double stamp_s = 0.0;
    {
      std::unique_lock<std::mutex> lock(st.mutex);
      st.wake.wait(lock, [&st] { return st.pending || st.stopping; });
      if (st.stopping) {
        return;
      }
      st.pending = false;
      data.swap(st.data);
      encoding = st.encoding;
      width = st.width;
      height = st.height;
      step = st.step;
      stamp_s = st.stamp_s;
    }
    decode(data, encoding, width, height, step, stamp_s);
  }
}

void Ros2Camera::decode(std::vector<std::uint8_t>& data, const std::string& encoding,
                        std::uint32_t width, std::uint32_t height, std::uint32_t step,
                        double stamp_s) {
  auto& st = static_cast<detail::CameraState&>(*state_);
  cv::Mat bgr;
  const std::string name = image_->topicName();
  if (format_ == CameraFormat::compressed) {
    try {
      bgr = cv::imdecode(cv::Mat(1, static_cast<int>(data.size()), CV_8UC1, data.data()),
                         cv::IMREAD_COLOR);
    } catch (const cv::Exception&) {
      bgr.release();
    }
    if (bgr.empty() || bgr.type() != CV_8UC3) {
      st.refuse(name, "decode: a compressed image OpenCV cannot decode (JPEG, PNG expected)");
      return;
    }
  } else {
    const int type = encoding == "mono8" ? CV_8UC1 : CV_8UC3;
    const cv::Mat view(static_cast<int>(height), static_cast<int>(width), type, data.data(), step);
    if (encoding == "bgr8") {
      bgr = view.clone();
    } else if (encoding == "rgb8") {
      cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
    } else {
      cv::cvtColor(view, bgr, cv::COLOR_GRAY2BGR);
    }
  }
  agent::CameraFrame f;
  f.stamp_s = stamp_s;
  f.bgr = bgr;
  std::lock_guard<std::mutex> lock(st.mutex);
  f.frame_id = st.next_id++;
  st.last_width = bgr.cols;
  st.last_height = bgr.rows;
  st.ready = std::move(f);  // a frame not taken yet is replaced: the newest wins
  ++st.decoded;
  if (st.data.capacity() == 0) {
    st.data.swap(data);  // give the buffer back for the next sample
  }
}

agent::StreamStats Ros2Camera::stats() const {
  const auto& st = static_cast<const detail::CameraState&>(*state_);
  std::lock_guard<std::mutex> lock(st.mutex);
  agent::StreamStats s = st.rate.stats();
  s.width_px = st.last_width;
  s.height_px = st.last_height;
  return s;
}

std::uint64_t Ros2Camera::refused() const {
  return state_->refused.load();
}

CameraFormat Ros2Camera::format() const {
  return format_;
}

}  // namespace clickgo::ros2
