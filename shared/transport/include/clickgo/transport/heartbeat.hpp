#pragma once
/// @file heartbeat.hpp
/// @brief The heartbeat exchange of one link and its clock estimate: round-trip time and
/// clock offset from NTP-style echoes (messages.hpp). One implementation for both ends: the
/// console keeps one for its robot, the agent one per console. Pure: times are passed in.
///
/// What a forger cannot do: an echo counts only when it answers a heartbeat this exchange
/// sent (the same sequence number and the same send stamp, among the last kSentKept), each
/// echo once; samples with a negative round trip, or with the peer answering before it
/// received, are rejected; the offset is the one of the lowest-round-trip sample of a short
/// window, so one odd sample neither moves it for long nor keeps it. The caller feeds only
/// heartbeats of its peer's participant (Sender), never by sender_id.

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <utility>

#include "clickgo/transport/messages.hpp"

namespace clickgo::transport {

/// @brief One measurement from t1 (local send), t2 (peer receive), t3 (peer send),
/// t4 (local receive).
struct LinkSample {
  double rtt_s = 0.0;
  double offset_s = 0.0;  ///< peer clock minus local clock
};

/// @brief Keeps the recent samples; the offset is the one of the lowest-RTT sample (the
/// least disturbed by queueing), the RTT shown is a short median.
class ClockSync {
 public:
  explicit ClockSync(std::size_t window = 16) : window_(window) {}
  /// @brief Adds a sample; rejects impossible ones (negative RTT, t3 < t2, t4 < t1,
  /// non-finite, RTT over kMaxRttS).
  std::optional<LinkSample> add(double t1_s, double t2_s, double t3_s, double t4_s);
  bool valid() const { return !samples_.empty(); }
  /// @brief Median RTT of the window (0 if none).
  double rttS() const;
  /// @brief Offset of the lowest-RTT sample of the window (0 if none).
  double offsetS() const;
  void reset() { samples_.clear(); }
  static constexpr double kMaxRttS = 30.0;

 private:
  std::size_t window_;
  std::deque<LinkSample> samples_;
};

/// @brief One end of a heartbeat exchange: builds outgoing heartbeats that echo the peer's
/// last one and turns the peer's echoes of ours into samples.
class HeartbeatExchange {
 public:
  explicit HeartbeatExchange(std::string own_name) : name_(std::move(own_name)) {}
  /// @brief The heartbeat to send at local time now_s (remembered for its echo).
  Heartbeat makeHeartbeat(double now_s);
  /// @brief A heartbeat of the peer, received at local time now_s. Returns a sample when it
  /// echoes one of ours not echoed before.
  std::optional<LinkSample> onReceive(const Heartbeat& hb, double now_s);
  /// @brief hb echoes one of the last kSentKept heartbeats this exchange made (a peer that
  /// answers several exchanges, as the agent answers every console, sends the others'
  /// too: they are not about this link).
  bool answersOurs(const Heartbeat& hb) const;
  const ClockSync& sync() const { return sync_; }
  const std::string& name() const { return name_; }
  /// @brief Send stamp (peer clock) of the peer's last heartbeat; nullopt before one.
  std::optional<double> peerSendStamp() const;
  /// @brief Forgets the peer (a new link): what was sent, echo state and clock samples.
  void reset();
  static constexpr std::size_t kSentKept = 32;

 private:
  std::string name_;
  std::uint64_t seq_ = 0;
  std::deque<std::pair<std::uint64_t, double>> sent_;  ///< (seq, send stamp), newest last
  bool have_peer_ = false;
  std::uint64_t peer_seq_ = 0;
  double peer_send_s_ = 0.0;
  double peer_receive_s_ = 0.0;
  std::uint64_t last_echo_seq_ = 0;
  ClockSync sync_;
};

}  // namespace clickgo::transport
