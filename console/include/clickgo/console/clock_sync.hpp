#pragma once
/// @file clock_sync.hpp
/// @brief Round-trip time and clock offset from heartbeat echoes (NTP style, messages.hpp).
/// Pure: times are passed in, nothing reads a clock.

#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "clickgo/transport/messages.hpp"

namespace clickgo::console {

/// @brief One measurement: t1 (console send), t2 (robot receive), t3 (robot send),
/// t4 (console receive).
struct LinkSample {
  double rtt_s = 0.0;
  double offset_s = 0.0;  ///< robot clock minus console clock
};

/// @brief Keeps the recent samples; the offset is the one of the lowest-RTT sample (the
/// least disturbed by queueing), the RTT shown is a short median.
class ClockSync {
 public:
  explicit ClockSync(std::size_t window = 16) : window_(window) {}
  /// @brief Adds a sample; rejects impossible ones (negative RTT, non-finite).
  std::optional<LinkSample> add(double t1_s, double t2_s, double t3_s, double t4_s);
  bool valid() const { return !samples_.empty(); }
  /// @brief Median RTT of the window (0 if none).
  double rttS() const;
  /// @brief Offset of the lowest-RTT sample of the window (0 if none).
  double offsetS() const;
  void reset() { samples_.clear(); }

 private:
  std::size_t window_;
  std::deque<LinkSample> samples_;
};

/// @brief The console side of the heartbeat exchange: builds outgoing heartbeats that echo
/// the last robot heartbeat and turns incoming echoes into samples.
class HeartbeatExchange {
 public:
  explicit HeartbeatExchange(std::string console_id) : id_(std::move(console_id)) {}
  /// @brief The heartbeat to send at console time now_s.
  transport::Heartbeat makeHeartbeat(double now_s);
  /// @brief Handles a received heartbeat (ignores our own); returns a sample when the
  /// heartbeat echoes one of ours. Sets `from_peer` when it came from another sender.
  std::optional<LinkSample> onReceive(const transport::Heartbeat& hb, double now_s,
                                      bool* from_peer = nullptr);
  const ClockSync& sync() const { return sync_; }
  const std::string& id() const { return id_; }
  void reset();

 private:
  std::string id_;
  std::uint64_t seq_ = 0;
  std::uint64_t peer_seq_ = 0;
  double peer_send_s_ = 0.0;
  double peer_receive_s_ = 0.0;
  std::uint64_t last_echo_seq_ = 0;
  ClockSync sync_;
};

}  // namespace clickgo::console
