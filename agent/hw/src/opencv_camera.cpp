#include "clickgo/hw/opencv_camera.hpp"

#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>

namespace clickgo::hw {

namespace {

double systemNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

bool isIndex(const std::string& s) {
  if (s.empty() || s.size() > 4) return false;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

bool isRegularFile(const std::string& s) {
  struct stat st {};
  return ::stat(s.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string sizeText(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

/// 8UC3 BGR from whatever the back-end gave (gray, BGRA, 16-bit); empty when it cannot.
cv::Mat toBgr8(const cv::Mat& in) {
  if (in.empty()) return {};
  cv::Mat m = in;
  if (m.depth() != CV_8U) {
    const double scale = m.depth() == CV_16U ? 1.0 / 256.0 : 1.0;
    m.convertTo(m, CV_8U, scale);
  }
  cv::Mat out;
  switch (m.channels()) {
    case 3:
      out = m;
      break;
    case 1:
      cv::cvtColor(m, out, cv::COLOR_GRAY2BGR);
      break;
    case 4:
      cv::cvtColor(m, out, cv::COLOR_BGRA2BGR);
      break;
    default:
      return {};
  }
  return out;
}

}  // namespace

core::CameraIntrinsics OpenCvCamera::intrinsicsForSize(const core::CameraIntrinsics& calib,
                                                       int width_px, int height_px,
                                                       SizeMismatch policy,
                                                       const std::string& source) {
  if (calib.width_px <= 0 || calib.height_px <= 0 ||
      (width_px == calib.width_px && height_px == calib.height_px)) {
    return calib;
  }
  const std::string what = "camera '" + source + "': frame size " +
                           sizeText(width_px, height_px) + " is not the calibration's " +
                           sizeText(calib.width_px, calib.height_px);
  if (width_px <= 0 || height_px <= 0) throw std::runtime_error(what);
  if (policy == SizeMismatch::Refuse) {
    throw std::runtime_error(what +
                             " (refused: recalibrate at this size, request the calibration's "
                             "size, or opt in to scaling for a camera known to scale)");
  }
  // Same aspect ratio within a pixel of rounding.
  const double sx = static_cast<double>(width_px) / calib.width_px;
  const double sy = static_cast<double>(height_px) / calib.height_px;
  if (std::abs(sx * calib.height_px - height_px) > 1.0 ||
      std::abs(sy * calib.width_px - width_px) > 1.0) {
    throw std::runtime_error(what + " and its aspect ratio differs (refused even with scaling)");
  }
  core::CameraIntrinsics k = calib;
  k.width_px = width_px;
  k.height_px = height_px;
  k.fx *= sx;
  k.fy *= sy;
  // Pixel centres: a pixel edge scales, so (c + 0.5) scales.
  k.cx = (calib.cx + 0.5) * sx - 0.5;
  k.cy = (calib.cy + 0.5) * sy - 0.5;
  return k;  // distortion is on normalized coordinates: unchanged
}

OpenCvCamera::OpenCvCamera(OpenCvCameraOptions options) : options_(std::move(options)) {}

OpenCvCamera::~OpenCvCamera() { close(); }

void OpenCvCamera::open() {
  const std::string& src = options_.source;
  if (cap_) throw std::runtime_error("camera '" + src + "': already open");
  if (src.empty()) throw std::runtime_error("camera: empty source");
  auto cap = std::make_unique<cv::VideoCapture>();
  is_file_ = isRegularFile(src);
  bool opened = false;
  try {
    if (isIndex(src)) {
      opened = cap->open(std::atoi(src.c_str()), cv::CAP_ANY);
    } else {
      opened = cap->open(src, cv::CAP_ANY);
    }
  } catch (const cv::Exception& e) {
    throw std::runtime_error("camera '" + src + "': cannot open (" + e.what() + ")");
  }
  if (!opened || !cap->isOpened()) {
    throw std::runtime_error("camera '" + src +
                             "': cannot open (no such device, not a video, or no back-end "
                             "for it)");
  }
  if (!is_file_) {
    if (options_.width_px > 0) cap->set(cv::CAP_PROP_FRAME_WIDTH, options_.width_px);
    if (options_.height_px > 0) cap->set(cv::CAP_PROP_FRAME_HEIGHT, options_.height_px);
    if (options_.fps > 0) cap->set(cv::CAP_PROP_FPS, options_.fps);
  } else {
    const double file_fps = cap->get(cv::CAP_PROP_FPS);
    pace_fps_ = options_.fps > 0 ? options_.fps
                                 : (std::isfinite(file_fps) && file_fps > 0 && file_fps < 1000
                                        ? file_fps
                                        : 30.0);
  }
  // The first frame: proves the source delivers, and gives the size to check.
  cv::Mat raw;
  const double deadline = steadyNow() + options_.open_timeout_s;
  double stamp = 0.0;
  bool got = false;
  try {
    while (!got && steadyNow() < deadline) {
      if (cap->grab()) {
        stamp = systemNow();
        got = cap->retrieve(raw) && !raw.empty();
      } else if (is_file_) {
        break;
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
  } catch (const cv::Exception& e) {
    throw std::runtime_error("camera '" + src + "': cannot read a frame (" + e.what() + ")");
  }
  cv::Mat bgr = toBgr8(raw);
  if (!got || bgr.empty()) {
    throw std::runtime_error("camera '" + src + "': opened but gave no frame" +
                             (is_file_ ? " (not a video, or an empty one)" : ""));
  }
  if (options_.calibration && options_.calibration->width_px > 0 &&
      options_.calibration->height_px > 0) {
    intrinsics_ = intrinsicsForSize(*options_.calibration, bgr.cols, bgr.rows,
                                    options_.on_size_mismatch, src);  // throws when refused
  }
  accepted_w_ = bgr.cols;
  accepted_h_ = bgr.rows;
  cap_ = std::move(cap);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    agent::CameraFrame f;
    f.frame_id = next_id_++;
    f.stamp_s = stamp;
    f.bgr = bgr;
    latest_ = std::move(f);
    ++counters_.frames;
    arrivals_.push_back(stamp);
    last_local_s_ = stamp;
    last_w_ = bgr.cols;
    last_h_ = bgr.rows;
  }
  running_ = true;
  thread_ = std::thread([this] { run(); });
}

void OpenCvCamera::close() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
  if (cap_) {
    try {
      cap_->release();
    } catch (const cv::Exception&) {
    }
    cap_.reset();
  }
}

bool OpenCvCamera::acceptSize(int w, int h) { return w == accepted_w_ && h == accepted_h_; }

void OpenCvCamera::run() {
  const double t0 = steadyNow();
  std::uint64_t played = 1;  // file frames played since t0 (the first came from open())
  int consecutive_failures = 0;
  while (running_) {
    if (is_file_ && pace_fps_ > 0) {
      const double due = t0 + static_cast<double>(played) / pace_fps_;
      while (running_ && steadyNow() < due) {
        const double left = due - steadyNow();
        std::this_thread::sleep_for(std::chrono::duration<double>(std::min(left, 0.02)));
      }
      if (!running_) break;
    }
    cv::Mat raw;
    double stamp = 0.0;
    bool got = false;
    try {
      if (cap_->grab()) {
        stamp = systemNow();
        got = cap_->retrieve(raw) && !raw.empty();
      }
    } catch (const cv::Exception& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      last_problem_ = std::string("read: ") + e.what();
    }
    if (!got) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++counters_.read_failures;
      }
      if (is_file_) {
        if (!options_.loop_file || consecutive_failures > 0) {
          ended_ = true;  // the end (or a file that cannot be read from its start again)
          break;
        }
        ++consecutive_failures;
        bool rewound = false;
        try {
          rewound = cap_->set(cv::CAP_PROP_POS_FRAMES, 0);
        } catch (const cv::Exception&) {
        }
        if (!rewound) {
          ended_ = true;
          break;
        }
        std::lock_guard<std::mutex> lock(mutex_);
        ++counters_.loops;
        continue;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      continue;
    }
    consecutive_failures = 0;
    ++played;
    cv::Mat bgr = toBgr8(raw);
    std::lock_guard<std::mutex> lock(mutex_);
    if (bgr.empty() || !acceptSize(bgr.cols, bgr.rows)) {
      ++counters_.refused_size;
      last_problem_ = "camera '" + options_.source + "': frame size " +
                      sizeText(raw.cols, raw.rows) + " is not " +
                      sizeText(accepted_w_, accepted_h_) + " (dropped)";
      continue;
    }
    if (latest_) ++counters_.replaced;
    agent::CameraFrame f;
    f.frame_id = next_id_++;
    f.stamp_s = stamp;
    f.bgr = std::move(bgr);
    latest_ = std::move(f);
    ++counters_.frames;
    arrivals_.push_back(stamp);
    while (arrivals_.size() > 2 && stamp - arrivals_.front() > 1.5) arrivals_.pop_front();
    last_local_s_ = stamp;
    last_w_ = latest_->bgr.cols;
    last_h_ = latest_->bgr.rows;
  }
}

std::optional<agent::CameraFrame> OpenCvCamera::takeFrame() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<agent::CameraFrame> out = std::move(latest_);
  latest_.reset();
  return out;
}

agent::StreamStats OpenCvCamera::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  agent::StreamStats s;
  s.samples = counters_.frames;
  s.last_local_s = last_local_s_;
  s.width_px = last_w_;
  s.height_px = last_h_;
  if (arrivals_.size() >= 2 && arrivals_.back() > arrivals_.front()) {
    s.rate_hz =
        static_cast<double>(arrivals_.size() - 1) / (arrivals_.back() - arrivals_.front());
  }
  return s;
}

OpenCvCameraCounters OpenCvCamera::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

std::optional<core::CameraIntrinsics> OpenCvCamera::intrinsics() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return intrinsics_;
}

std::string OpenCvCamera::lastProblem() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_problem_;
}

}  // namespace clickgo::hw
