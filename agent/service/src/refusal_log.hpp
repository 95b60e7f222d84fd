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

/// @brief One log line per kind of refusal (console, topic, code) per second at most.
class RefusalLog {
 public:
  explicit RefusalLog(double period_s = 1.0, std::size_t max_kinds = 1024)
      : period_s_(period_s), max_kinds_(max_kinds) {}
  /// @brief `count` refusals of `kind` at now_s. Returns how many to report in a line now
  /// (these and the ones held back since the last line), or 0 to stay quiet.
  std::uint64_t admit(const std::string& kind, double now_s, std::uint64_t count = 1);

 private:
  struct Entry {
    double last_line_s = 0.0;
    std::uint64_t held = 0;
  };
  double period_s_;
  std::size_t max_kinds_;
  std::unordered_map<std::string, Entry> kinds_;
};

}  // namespace clickgo::service::detail
