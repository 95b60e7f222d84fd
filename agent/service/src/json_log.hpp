#pragma once
// Internal: the event log of docs/CONTRACT.md §Agent events (JSON lines on stdout with
// --log-json, else stderr).

#include <mutex>
#include <nlohmann/json.hpp>
#include <ostream>

namespace clickgo::service::detail {

class EventLog {
 public:
  EventLog(std::ostream& out, bool json) : out_(out), json_(json) {}

  /// @brief Writes one event: {"t":t_s,"event":name, ...fields}. Thread-safe, flushed.
  void write(double t_s, const char* event, const nlohmann::ordered_json& fields = {});

 private:
  std::ostream& out_;
  bool json_;
  std::mutex mutex_;
};

}  // namespace clickgo::service::detail
