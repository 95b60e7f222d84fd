#pragma once
/// @file inbox.hpp
/// @brief Internal: the bounded hand-off of DDS input to the control thread. Fast DDS
/// threads post; the control thread takes everything at once, in arrival order.
///
/// Bounds, per console (writing participant), between two takes: the newest velocity command
/// and the newest heartbeat replace older ones in place; at most kGoals goals and kControls
/// control commands are queued, the excess is counted and refused `rate_limited` by the
/// caller; at most kConsoles consoles have input queued, a newcomer beyond that only gets its
/// `stop` through. A `stop` is never dropped: one stop per console is always queued (a second
/// one before the take would do nothing more), and a stop from a console that finds the
/// table full is kept aside and taken first. Goals, velocity and control commands (other
/// than stop, take_control and release_control) of a console that is not in control are
/// counted, not queued: the control thread refuses them `not_in_control` by the count.
/// Link reports (any console, in control or not) are kept like heartbeats, newest only, with
/// a keyframe request of a replaced report carried over.

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "clickgo/agent/clock.hpp"
#include "clickgo/transport/messages.hpp"
#include "clickgo/transport/node.hpp"

namespace clickgo::service::detail {

/// A writer of the console went away (unmatched or liveliness lost).
struct WriterGone {};
/// The controller's cmd_velocity stream missed its deadline (who is unknown to DDS here).
struct DeadlineMissed {};
/// A sample dropped by the transport (over a bound, unknown word).
struct Rejected {
  const char* topic = "";
  std::string why;
};

struct Inbound {
  std::variant<transport::CmdGoal, transport::CmdControl, transport::CmdVelocity,
               transport::Heartbeat, transport::LinkReport, WriterGone, DeadlineMissed, Rejected>
      message;
  transport::Sender from;
  double received_steady_s = 0.0;
  double received_wall_s = 0.0;
};

/// Commands the inbox did not queue: refused by the caller with `code`
/// (`rate_limited`: more than it holds; `not_in_control`: from a console not in control).
struct Overflow {
  transport::Sender from;
  const char* topic = "";
  const char* code = "rate_limited";
  std::uint64_t count = 0;
};

class Inbox {
 public:
  static constexpr std::size_t kConsoles = 32;
  static constexpr std::size_t kGoals = 4;
  static constexpr std::size_t kControls = 16;
  static constexpr std::size_t kRejected = 4;

  /// From any thread. Wakes a waiting take when something was queued.
  void post(Inbound in);
  template <class M>
  void post(M message, const transport::Sender& from, double steady_s, double wall_s) {
    Inbound in;
    in.message = std::move(message);
    in.from = from;
    in.received_steady_s = steady_s;
    in.received_wall_s = wall_s;
    post(std::move(in));
  }

  struct Batch {
    std::vector<Inbound> items;       ///< arrival order (stops kept aside come first)
    std::vector<Overflow> overflow;   ///< per console and topic
    std::uint64_t dropped_other = 0;  ///< rejected-sample reports beyond kRejected
  };
  /// Takes everything queued.
  Batch take();
  /// Waits until a goal or control command is queued (velocity and heartbeats wait for the
  /// next cycle), stop_waiting() holds or timeout_s passes.
  void wait(double timeout_s, const std::function<bool()>& stop_waiting);
  void notify() { cv_.notify_all(); }
  /// The participant in control now (empty: nobody), set by the control thread.
  void setController(const std::string& participant);
  /// Items queued now (tests).
  std::size_t size() const;

 private:
  struct PerConsole {
    std::optional<std::size_t> velocity, heartbeat, link_report, stop;  ///< index in items_
    std::size_t goals = 0, controls = 0, rejected = 0;
    bool writer_gone = false;
    bool take_queued = false;  ///< a take_control is queued: what follows is not counted
    std::uint64_t goals_over = 0, controls_over = 0;
    std::uint64_t goals_not_in_control = 0, velocity_not_in_control = 0,
                  controls_not_in_control = 0;
  };
  /// Counts a command of a console not in control instead of queueing it; false when the
  /// message must be queued (stops, control changes, heartbeats, the controller's input).
  bool countNotInControl(const Inbound& in, PerConsole& pc) const;
  bool isStop(const Inbound& in) const;

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<Inbound> items_;
  std::map<std::string, PerConsole> per_console_;
  std::vector<Inbound> stops_aside_;  ///< at most one per console, kConsoles in all
  bool deadline_ = false;
  bool urgent_ = false;
  std::string controller_;  ///< a goal or control command waits: wake the control thread
  std::uint64_t dropped_other_ = 0;
};

/// @brief Callbacks of a reader of console input: every sample, rejection and lost writer
/// goes to the inbox with the writing participant (the agent's own, `self`, excepted: its
/// heartbeat reader also hears its heartbeat writer).
template <class M>
transport::ReaderCallbacks<M> inboxCallbacks(Inbox& inbox, const std::string& self,
                                             const agent::Clock& steady, const agent::Clock& wall) {
  transport::ReaderCallbacks<M> cb;
  const char* topic = transport::topicName(transport::TopicOf<M>::id);
  cb.on_sample = [&inbox, self, &steady, &wall](const M& m, const transport::Sender& from) {
    if (from.participant != self) {
      inbox.post(m, from, steady.now_s(), wall.now_s());
    }
  };
  cb.on_rejected = [&inbox, topic, &steady, &wall](const transport::Sender& from,
                                                   const std::string& why) {
    inbox.post(Rejected{topic, why}, from, steady.now_s(), wall.now_s());
  };
  cb.on_writer_gone = [&inbox, self, &steady, &wall](const transport::Sender& from) {
    if (from.participant != self) {
      inbox.post(WriterGone{}, from, steady.now_s(), wall.now_s());
    }
  };
  return cb;
}

}  // namespace clickgo::service::detail
