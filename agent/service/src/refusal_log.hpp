#pragma once
/// @file refusal_log.hpp
/// @brief Internal: bounded bookkeeping of console input — the goal ids already used, and
/// how often each kind of refusal was logged (so a flood is counted, not printed 20,000
/// times a second).

#include <cstdint>
#include <deque>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace clickgo::service::detail {

/// @brief The last `capacity` ids seen; the oldest is forgotten first.
class RecentIds {
 public:
  explicit RecentIds(std::size_t capacity = 4096) : capacity_(capacity) {}
  /// @return false when id is among the remembered ones (nothing changes then)
  bool insert(std::uint64_t id);
  std::size_t size() const { return order_.size(); }

 private:
  std::size_t capacity_;
  std::deque<std::uint64_t> order_;
  std::unordered_set<std::uint64_t> set_;
};

/// @brief One log line per kind of refusal (console, topic, code) per second at most; what
/// is held back is reported with a count, by the next line of its kind or by flush().
class RefusalLog {
 public:
  /// The line of a kind: what the caller logs.
  struct Line {
    std::string topic, code, message, console;
    std::uint64_t count = 0;
  };
  explicit RefusalLog(double period_s = 1.0, std::size_t max_kinds = 1024)
      : period_s_(period_s), max_kinds_(max_kinds) {}
  /// @brief `count` refusals of this kind at now_s. Returns how many to report in a line
  /// now (these and the ones held back since the last line), or 0 to stay quiet.
  std::uint64_t admit(const Line& line, double now_s);
  /// @brief The kinds with refusals held back for a period or longer, to be logged now.
  std::vector<Line> flush(double now_s);

 private:
  struct Entry {
    double last_line_s = 0.0;
    Line held;  ///< count = refusals held back
  };
  double period_s_;
  std::size_t max_kinds_;
  std::unordered_map<std::string, Entry> kinds_;
};

class EventLog;

/// @brief Every refused command: counted, remembered for the next nav_status, and logged
/// (`command_refused`, and `goal_refused` for goals) through a RefusalLog.
class Refusals {
 public:
  explicit Refusals(EventLog& log) : log_(log) {}
  /// @param log_t the log's time; now_s a steady clock (the once-a-second rule)
  void refuse(double log_t, double now_s, RefusalLog::Line line, const std::string& participant,
              std::uint64_t goal_id);
  /// @brief Logs what the once-a-second rule held back long enough.
  void flush(double log_t, double now_s);

  /// The refusal for the next nav_status (code empty when none).
  struct Pending {
    std::string code, reason, participant;
  };
  const Pending& pending() const { return pending_; }
  void clearPending() { pending_ = {}; }
  std::uint64_t commands() const { return commands_; }
  std::uint64_t goals() const { return goals_; }
  const std::string& last() const { return last_; }

 private:
  void write(double log_t, const RefusalLog::Line& line, std::uint64_t goal_id);
  EventLog& log_;
  RefusalLog rate_;
  Pending pending_;
  std::string last_;
  std::uint64_t commands_ = 0, goals_ = 0;
};

}  // namespace clickgo::service::detail
