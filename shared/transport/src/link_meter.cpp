#include "clickgo/transport/link_meter.hpp"

#include <algorithm>
#include <cmath>

namespace clickgo::transport {

namespace {

/// The q-quantile (0..1) of values, nearest rank; values is not empty.
double quantile(std::vector<double> values, double q) {
  const auto k = static_cast<std::size_t>(std::lround(q * static_cast<double>(values.size() - 1)));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

}  // namespace

LinkMeter::LinkMeter(double period_s) : period_s_(period_s > 0.0 ? period_s : 1.0) {}

void LinkMeter::onFrame(std::uint64_t frame_id, std::size_t bytes, double capture_stamp_s,
                        double arrival_s, std::optional<double> offset_s) {
  if (!window_start_s_) {
    window_start_s_ = arrival_s;
  }
  double delay_ms = -1.0;
  if (offset_s && std::isfinite(*offset_s) && std::isfinite(capture_stamp_s)) {
    // The capture time on this clock is capture_stamp_s - offset_s.
    delay_ms = 1000.0 * (arrival_s - (capture_stamp_s - *offset_s));
    if (delay_ms < 0.0 || delay_ms > 1e6) {
      delay_ms = -1.0;  // the offset is off (clocks not synchronised yet): not a figure
    }
  }
  constexpr std::size_t kMaxWindow = 4096;  // a window is a second: far above any frame rate
  if (window_.size() < kMaxWindow) {
    window_.push_back({frame_id, bytes, delay_ms});
  }
}

std::optional<LinkReport> LinkMeter::report(double now_s, double rtt_s, bool keyframe_request) {
  if (!window_start_s_) {
    window_start_s_ = now_s;
  }
  const double span_s = now_s - *window_start_s_;
  if (span_s < period_s_ && !keyframe_request) {
    return std::nullopt;
  }
  LinkReport r;
  r.stamp_s = now_s;
  r.seq = ++seq_;
  r.window_s = std::clamp(span_s, 0.0, 60.0);
  r.rtt_ms = rtt_s >= 0.0 && std::isfinite(rtt_s) ? 1000.0 * rtt_s : -1.0;
  r.keyframe_request = keyframe_request;
  if (!window_.empty()) {
    r.frames_received = static_cast<std::uint32_t>(window_.size());
    r.first_frame_id = window_.front().frame_id;
    r.last_frame_id = window_.front().frame_id;
    std::vector<double> delays;
    for (const Arrival& a : window_) {
      r.first_frame_id = std::min(r.first_frame_id, a.frame_id);
      r.last_frame_id = std::max(r.last_frame_id, a.frame_id);
      r.bytes_received += a.bytes;
      if (a.delay_ms >= 0.0) {
        delays.push_back(a.delay_ms);
      }
    }
    if (!delays.empty()) {
      r.delay_p50_ms = quantile(delays, 0.5);
      r.jitter_ms = quantile(delays, 0.9) - quantile(delays, 0.1);
    }
  }
  window_.clear();
  window_start_s_ = now_s;
  return r;
}

}  // namespace clickgo::transport
