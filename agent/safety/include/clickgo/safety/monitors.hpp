#pragma once
/// @file monitors.hpp
/// @brief Time-based safety monitors, all on the injected clock's seconds: the command
/// watchdog, the sensor staleness monitor, the link monitor and the replay guard.

#include <cstdint>
#include <optional>
#include <string>

#include "clickgo/core/states.hpp"

namespace clickgo::safety {

/// Tolerance of the timeout comparisons (sums of clock steps are not exact).
constexpr double kTimeEpsilon_s = 1e-9;

/// @brief Expired when nothing happened yet, or the last event is timeout_s old or older.
class Deadline {
 public:
  explicit Deadline(double timeout_s) : timeout_s_(timeout_s) {}
  /// @brief The event happened at now_s.
  void restart(double now_s) { last_s_ = now_s; }
  /// @brief Forget the last event (expired until the next one).
  void clear() { last_s_.reset(); }
  bool expired(double now_s) const {
    return !last_s_ || now_s - *last_s_ >= timeout_s_ - kTimeEpsilon_s;
  }
  std::optional<double> last() const { return last_s_; }
  double timeout() const { return timeout_s_; }

 private:
  double timeout_s_;
  std::optional<double> last_s_;
};

/// @brief No command for timeout_s -> expired (the robot must stop).
class CommandWatchdog : public Deadline {
 public:
  explicit CommandWatchdog(double timeout_s = 0.3) : Deadline(timeout_s) {}
  /// @brief A command arrived at now_s.
  void feed(double now_s) { restart(now_s); }
  std::optional<double> lastFeed() const { return last(); }
};

/// @brief A sensor stream that must keep arriving (lidar: 0.5 s); stale when nothing arrived
/// yet or the last sample is timeout_s old.
class StalenessMonitor : public Deadline {
 public:
  explicit StalenessMonitor(double timeout_s = 0.5) : Deadline(timeout_s) {}
  void onSample(double now_s) { restart(now_s); }
  bool stale(double now_s) const { return expired(now_s); }
  std::optional<double> lastSample() const { return last(); }
};

using core::LinkState;  // one definition with the console (core/states.hpp)
using core::linkStateName;

/// @brief The console link. Up when a console heartbeat arrives; lost when heartbeats stop
/// for heartbeat_timeout_s (0.4 s, so loss is declared within 0.5 s even at a 20 Hz check),
/// or at once when the console's command writer loses liveliness or the console's
/// heartbeat writer is unmatched (participant gone).
class LinkMonitor {
 public:
  explicit LinkMonitor(double heartbeat_timeout_s = 0.4) : timeout_s_(heartbeat_timeout_s) {}

  /// @brief A heartbeat from the console arrived at now_s.
  void onHeartbeat(double now_s);
  /// @brief The console's writer lost liveliness (alive=false) or regained it.
  void onLiveliness(bool alive, double now_s);
  /// @brief Number of console heartbeat writers matched changed.
  void onMatched(int matched_writers, double now_s);
  /// @brief Evaluates the timeout; returns the state now.
  LinkState update(double now_s);

  LinkState state() const { return state_; }
  /// @brief Injected-clock time of the last transition to up (the last reconnect).
  std::optional<double> upSince() const { return up_since_s_; }
  /// @brief Why the link was last declared lost ("heartbeat timeout", ...).
  const std::string& lostReason() const { return lost_reason_; }
  /// @brief Increments on every transition up (0 before the first).
  std::uint64_t connectCount() const { return connects_; }

 private:
  void setLost(const std::string& reason);
  double timeout_s_;
  LinkState state_ = LinkState::never;
  std::optional<double> last_heartbeat_s_;
  std::optional<double> up_since_s_;
  std::string lost_reason_;
  std::uint64_t connects_ = 0;
};

/// @brief Verdict on an incoming command.
enum class Admission { accepted, duplicate, before_reconnect, stale, future };
/// @brief "accepted", "duplicate", "before_reconnect", "stale", "future".
const char* admissionName(Admission a);

/// @brief Never replays commands of one sender (the caller keeps one per console and
/// stream): drops commands sent before the last reconnect (their stamps are older than the
/// first heartbeat after it, both on the sender's clock), commands older than max_age_s or
/// more than max_future_s ahead on the sender's clock corrected by the offset, and repeated
/// or out-of-order sequence numbers.
class ReplayGuard {
 public:
  explicit ReplayGuard(double max_age_s = 0.5, double max_future_s = 0.5)
      : max_age_s_(max_age_s), max_future_s_(max_future_s) {}
  /// @brief The link came up again; sender_stamp_s is the send stamp of the heartbeat that
  /// brought it up. Sequence numbers restart being tracked.
  void onReconnect(double sender_stamp_s);
  /// @brief Checks a command (sender stamp, sender seq) against local_now_s (local wall
  /// clock) with the offset (sender - local). A missing offset skips the age and future
  /// tests. A refused command changes nothing.
  Admission admit(double sender_stamp_s, std::uint64_t seq, double local_now_s,
                  std::optional<double> offset_s);

 private:
  double max_age_s_;
  double max_future_s_;
  std::optional<double> reconnect_stamp_s_;
  std::optional<std::uint64_t> last_seq_;
  double last_stamp_s_ = 0.0;
};

}  // namespace clickgo::safety
