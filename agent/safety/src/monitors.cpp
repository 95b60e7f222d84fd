#include "clickgo/safety/monitors.hpp"

#include <cmath>

namespace clickgo::safety {

void LinkMonitor::onHeartbeat(double now_s) {
  last_heartbeat_s_ = now_s;
  if (state_ != LinkState::up) {
    state_ = LinkState::up;
    up_since_s_ = now_s;
    lost_reason_.clear();
    ++connects_;
  }
}

void LinkMonitor::setLost(const std::string& reason) {
  if (state_ == LinkState::up) {
    state_ = LinkState::lost;
    lost_reason_ = reason;
  }
  // A heartbeat already in flight must not bring the link back by itself: only a heartbeat
  // arriving after this point does (last_heartbeat_s_ is cleared).
  last_heartbeat_s_.reset();
}

void LinkMonitor::onLiveliness(bool alive, double /*now_s*/) {
  if (!alive) {
    setLost("console liveliness lost");
  }
}

void LinkMonitor::onMatched(int matched_writers, double /*now_s*/) {
  if (matched_writers <= 0) {
    setLost("console gone");
  }
}

LinkState LinkMonitor::update(double now_s) {
  if (state_ == LinkState::up &&
      (!last_heartbeat_s_ || now_s - *last_heartbeat_s_ >= timeout_s_ - kTimeEpsilon_s)) {
    setLost("heartbeat timeout");
  }
  return state_;
}

const char* admissionName(Admission a) {
  switch (a) {
    case Admission::accepted:
      return "accepted";
    case Admission::duplicate:
      return "duplicate";
    case Admission::before_reconnect:
      return "before_reconnect";
    case Admission::stale:
      return "stale";
    case Admission::future:
      return "future";
  }
  return "accepted";
}

void ReplayGuard::onReconnect(double sender_stamp_s) {
  reconnect_stamp_s_ = sender_stamp_s;
  last_seq_.reset();
}

Admission ReplayGuard::admit(double sender_stamp_s, std::uint64_t seq, double local_now_s,
                             std::optional<double> offset_s) {
  if (!std::isfinite(sender_stamp_s)) {
    return Admission::stale;
  }
  if (reconnect_stamp_s_ && sender_stamp_s < *reconnect_stamp_s_) {
    return Admission::before_reconnect;
  }
  if (offset_s) {
    const double age = local_now_s - (sender_stamp_s - *offset_s);
    if (age > max_age_s_) {
      return Admission::stale;
    }
    if (-age > max_future_s_) {
      return Admission::future;
    }
  }
  if (last_seq_ && seq <= *last_seq_ && sender_stamp_s <= last_stamp_s_) {
    return Admission::duplicate;
  }
  last_seq_ = seq;
  last_stamp_s_ = sender_stamp_s;
  return Admission::accepted;
}

}  // namespace clickgo::safety
