#include "clickgo/console/video_pipeline.hpp"

#include <opencv2/imgproc.hpp>
#include <utility>

namespace clickgo::console {

namespace {

QImage toImage(const cv::Mat& bgr) {
  QImage img(bgr.cols, bgr.rows, QImage::Format_RGB32);
  cv::Mat wrapped(bgr.rows, bgr.cols, CV_8UC4, img.bits(),
                  static_cast<std::size_t>(img.bytesPerLine()));
  cv::cvtColor(bgr, wrapped, cv::COLOR_BGR2BGRA);  // RGB32 is B, G, R, 0xff in memory
  return img;
}

}  // namespace

bool VideoPipeline::push(const transport::VideoFrame& f, double now_s,
                         std::optional<double> offset_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++counters_.received;
  meter_.onFrame(f.frame_id, f.data.size(), f.stamp_s, now_s, offset_s);
  bool gap = false;
  if (last_seq_ != 0 && f.seq > last_seq_ + 1) {
    counters_.lost += f.seq - last_seq_ - 1;
    gap = true;
  }
  if (f.seq != 0) {
    last_seq_ = f.seq;
  }
  if (f.encoding != "h264") {
    queue_.clear();  // a JPEG picture stands alone: only the newest matters
  } else if (queue_.size() >= kQueued) {
    queue_.clear();  // the decoder cannot keep up: start again at a keyframe
    gap = true;
  }
  // The H.264 pictures after a lost one refer to it: the decoder starts again at an IDR.
  queue_.push_back({f, now_s, gap && f.encoding == "h264"});
  const bool post = !decode_posted_;
  decode_posted_ = true;
  return post;
}

std::optional<ShownFrame> VideoPipeline::decode(double now_s, std::string* error) {
  std::deque<Queued> work;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    work.swap(queue_);
    decode_posted_ = false;
  }
  if (error != nullptr) {
    error->clear();
  }
  std::optional<ShownFrame> shown;
  std::optional<cv::Mat> picture;
  std::uint64_t decoded = 0, failed = 0;
  bool h264 = false;
  std::size_t batch_bytes = 0;
  for (Queued& q : work) {
    if (q.after_gap) {
      decoder_.reset();
    }
    const auto encoding = video::parseEncoding(q.frame.encoding);
    h264 = encoding == video::Encoding::h264;
    std::string why;
    std::optional<cv::Mat> bgr;
    if (!encoding) {
      why = "unknown encoding '" + q.frame.encoding + "'";
    } else {
      bgr = decoder_.decode(*encoding, q.frame.data, &why);
    }
    if (!bgr) {
      ++failed;
      if (error != nullptr) {
        *error = "frame " + std::to_string(q.frame.frame_id) + ": " + why;
      }
      continue;
    }
    ++decoded;
    batch_bytes += q.frame.data.size();
    picture = std::move(bgr);
    ShownFrame out;
    q.frame.data.clear();
    q.frame.data.shrink_to_fit();
    out.meta = std::move(q.frame);
    out.receive_s = q.receive_s;
    shown = std::move(out);
  }
  if (shown && picture) {
    QImage img = toImage(*picture);
    auto& m = shown->meta;
    if (m.width_px <= 0 || m.height_px <= 0) {
      m.width_px = img.width();
      m.height_px = img.height();
    } else if (img.width() != m.width_px || img.height() != m.height_px) {
      // Sent smaller to fit the link: shown at the camera's size, where clicks are.
      img = img.scaled(m.width_px, m.height_px, Qt::IgnoreAspectRatio, Qt::SmoothTransformation);
    }
    shown->image = std::move(img);
    shown->decoded_s = now_s;
    shown->bytes = batch_bytes;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  counters_.decoded += decoded;
  counters_.undecodable += failed;
  if (!work.empty()) {
    want_keyframe_ = h264 && decoder_.waitingForKeyframe();
  }
  return shown;
}

std::optional<transport::LinkReport> VideoPipeline::report(double now_s, double rtt_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  bool ask =
      want_keyframe_ && now_s - last_request_s_ >= kKeyframeRequestGap_s && counters_.received > 0;
  auto r = meter_.report(now_s, rtt_s, ask);
  if (r && ask) {
    last_request_s_ = now_s;
    ++counters_.keyframe_requests;
  }
  return r;
}

void VideoPipeline::reset() {
  std::lock_guard<std::mutex> lock(mutex_);
  queue_.clear();
  last_seq_ = 0;
  want_keyframe_ = true;
  meter_ = transport::LinkMeter();
  decoder_.reset();
}

VideoPipeline::Counters VideoPipeline::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

}  // namespace clickgo::console
