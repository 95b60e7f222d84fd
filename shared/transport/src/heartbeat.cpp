#include "clickgo/transport/heartbeat.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace clickgo::transport {

std::optional<LinkSample> ClockSync::add(double t1_s, double t2_s, double t3_s, double t4_s) {
  if (!std::isfinite(t1_s) || !std::isfinite(t2_s) || !std::isfinite(t3_s) ||
      !std::isfinite(t4_s)) {
    return std::nullopt;
  }
  if (t4_s < t1_s || t3_s < t2_s) {
    return std::nullopt;  // arrived before it was sent, or answered before it was received
  }
  LinkSample s;
  s.rtt_s = (t4_s - t1_s) - (t3_s - t2_s);
  s.offset_s = 0.5 * ((t2_s - t1_s) + (t3_s - t4_s));
  if (s.rtt_s < -1e-4 || s.rtt_s > kMaxRttS) {
    return std::nullopt;
  }
  s.rtt_s = std::max(0.0, s.rtt_s);
  samples_.push_back(s);
  while (samples_.size() > window_) {
    samples_.pop_front();
  }
  return s;
}

double ClockSync::rttS() const {
  if (samples_.empty()) {
    return 0.0;
  }
  std::vector<double> r;
  r.reserve(samples_.size());
  for (const auto& s : samples_) {
    r.push_back(s.rtt_s);
  }
  std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
  return r[r.size() / 2];
}

double ClockSync::offsetS() const {
  if (samples_.empty()) {
    return 0.0;
  }
  const auto best =
      std::min_element(samples_.begin(), samples_.end(),
                       [](const auto& a, const auto& b) { return a.rtt_s < b.rtt_s; });
  return best->offset_s;
}

Heartbeat HeartbeatExchange::makeHeartbeat(double now_s) {
  Heartbeat hb;
  hb.sender_id = name_;
  hb.seq = ++seq_;
  hb.send_stamp_s = now_s;
  if (have_peer_) {
    hb.echo_seq = peer_seq_;
    hb.echo_send_stamp_s = peer_send_s_;
    hb.echo_receive_stamp_s = peer_receive_s_;
  }
  sent_.emplace_back(hb.seq, hb.send_stamp_s);
  while (sent_.size() > kSentKept) {
    sent_.pop_front();
  }
  return hb;
}

std::optional<LinkSample> HeartbeatExchange::onReceive(const Heartbeat& hb, double now_s) {
  if (!std::isfinite(hb.send_stamp_s)) {
    return std::nullopt;
  }
  have_peer_ = true;
  peer_seq_ = hb.seq;
  peer_send_s_ = hb.send_stamp_s;
  peer_receive_s_ = now_s;
  // An echo of one of ours (sequence number and stamp), each echo used once (the peer
  // repeats its last echo until our next heartbeat reaches it).
  if (hb.echo_seq == 0 || hb.echo_seq == last_echo_seq_) {
    return std::nullopt;
  }
  if (!answersOurs(hb)) {
    return std::nullopt;
  }
  last_echo_seq_ = hb.echo_seq;
  return sync_.add(hb.echo_send_stamp_s, hb.echo_receive_stamp_s, hb.send_stamp_s, now_s);
}

bool HeartbeatExchange::answersOurs(const Heartbeat& hb) const {
  return hb.echo_seq != 0 && std::any_of(sent_.begin(), sent_.end(), [&](const auto& s) {
           return s.first == hb.echo_seq && s.second == hb.echo_send_stamp_s;
         });
}

std::optional<double> HeartbeatExchange::peerSendStamp() const {
  if (!have_peer_) {
    return std::nullopt;
  }
  return peer_send_s_;
}

void HeartbeatExchange::reset() {
  sent_.clear();
  have_peer_ = false;
  peer_seq_ = 0;
  peer_send_s_ = 0.0;
  peer_receive_s_ = 0.0;
  last_echo_seq_ = 0;
  sync_.reset();
}

}  // namespace clickgo::transport
