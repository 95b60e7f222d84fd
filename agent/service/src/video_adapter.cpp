#include "clickgo/service/video_adapter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace clickgo::service {

namespace {

constexpr double kSentMemory_s = 10.0;
/// Frame-rate and resolution steps by bitrate (H.264 at 640x480: 500 kbit/s at 30 fps is
/// about 36 dB; below ~400 kbit/s fewer, better pictures beat many poor ones). Going up a
/// step needs 15 % more than its threshold, so the plan does not flap.
struct Step {
  double min_kbps;
  double fps;
  double scale;
};
constexpr Step kSteps[] = {
    {400.0, 30.0, 1.0}, {250.0, 20.0, 1.0}, {150.0, 15.0, 1.0}, {0.0, 10.0, 0.5}};
constexpr double kStepUpMargin = 1.15;

std::string percent(double fraction) {
  return std::to_string(static_cast<int>(std::lround(100.0 * fraction))) + " %";
}

}  // namespace

VideoAdapter::VideoAdapter(VideoAdapterSettings settings)
    : settings_(settings), bitrate_kbps_(settings.target_kbps) {
  if (settings_.target_kbps < settings_.min_kbps || settings_.min_kbps <= 0) {
    throw std::invalid_argument("video: target bitrate " + std::to_string(settings_.target_kbps) +
                                " kbit/s is below the minimum " +
                                std::to_string(settings_.min_kbps));
  }
  if (!(settings_.max_fps > 0.0)) {
    throw std::invalid_argument("video: the frame rate must be positive");
  }
  plan_.bitrate_kbps = settings_.target_kbps;
  plan_.frame_rate_hz = settings_.max_fps;
  shape();
}

void VideoAdapter::sent(std::uint64_t frame_id, double now_s) {
  sent_.emplace_back(frame_id, now_s);
  while (!sent_.empty() && sent_.front().second < now_s - kSentMemory_s) {
    sent_.pop_front();
  }
}

LinkJudgement VideoAdapter::report(const std::string& console, const transport::LinkReport& r,
                                   double now_s) {
  LinkJudgement j;
  Console& c = consoles_[console];
  c.last_report_s = now_s;
  if (r.window_s > 0.0) {
    j.received_kbps = 8.0 * static_cast<double>(r.bytes_received) / 1000.0 / r.window_s;
  }
  // Loss: what this agent sent with ids in [first, last] against what arrived. A window
  // with fewer than 5 frames sent says little either way.
  std::size_t sent_in_window = 0;
  for (const auto& [id, t] : sent_) {
    sent_in_window += id >= r.first_frame_id && id <= r.last_frame_id ? 1 : 0;
  }
  if (r.frames_received > 0 && sent_in_window >= 5) {
    j.loss = std::clamp(
        1.0 - static_cast<double>(r.frames_received) / static_cast<double>(sent_in_window), 0.0,
        1.0);
  }
  if (r.delay_p50_ms >= 0.0) {
    c.min_delay_ms =
        c.min_delay_ms < 0.0 ? r.delay_p50_ms : std::min(c.min_delay_ms, r.delay_p50_ms);
    j.queue_ms = r.delay_p50_ms - c.min_delay_ms;
  }
  const bool nothing = r.frames_received == 0 && sent_in_window >= 5;
  j.congested =
      nothing || j.loss > settings_.loss_congested || j.queue_ms > settings_.queue_congested_ms;
  j.clear = !j.congested && j.loss < settings_.loss_clear && j.queue_ms < settings_.queue_clear_ms;

  if (j.congested) {
    // Below what arrived, so the queue drains; never below the minimum.
    double next = bitrate_kbps_ * settings_.decrease_factor;
    if (j.received_kbps > 0.0) {
      next = std::min(next, j.received_kbps * 0.9);
    }
    bitrate_kbps_ = std::max<double>(settings_.min_kbps, next);
    plan_.reason =
        nothing ? std::string("nothing arrived")
        : j.loss > settings_.loss_congested
            ? "loss " + percent(j.loss)
            : "delay +" + std::to_string(static_cast<int>(std::lround(j.queue_ms))) + " ms";
  } else if (j.clear && bitrate_kbps_ < settings_.target_kbps) {
    bitrate_kbps_ =
        std::min<double>(settings_.target_kbps, bitrate_kbps_ * settings_.increase_factor);
  }
  if (bitrate_kbps_ >= settings_.target_kbps) {
    plan_.reason.clear();
  }
  shape();
  return j;
}

VideoPlan VideoAdapter::plan(double now_s) {
  for (auto it = consoles_.begin(); it != consoles_.end();) {
    it = now_s - it->second.last_report_s > settings_.report_timeout_s ? consoles_.erase(it)
                                                                       : std::next(it);
  }
  if (consoles_.empty() && bitrate_kbps_ < settings_.target_kbps) {
    // Nobody reports: a console that joins starts from the target and adapts from there.
    bitrate_kbps_ = settings_.target_kbps;
    plan_.reason.clear();
    shape();
  }
  return plan_;
}

void VideoAdapter::shape() {
  plan_.bitrate_kbps = static_cast<int>(std::lround(bitrate_kbps_));
  // Down while below the step's threshold, up while 15 % above the next one's.
  while (step_ + 1 < std::size(kSteps) && bitrate_kbps_ < kSteps[step_].min_kbps) {
    ++step_;
  }
  while (step_ > 0 && bitrate_kbps_ >= kSteps[step_ - 1].min_kbps * kStepUpMargin) {
    --step_;
  }
  plan_.frame_rate_hz = std::min(settings_.max_fps, kSteps[step_].fps);
  plan_.scale = kSteps[step_].scale;
}

}  // namespace clickgo::service
