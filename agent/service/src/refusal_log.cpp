#include "refusal_log.hpp"

#include "json_log.hpp"

namespace clickgo::service::detail {

bool RecentIds::insert(std::uint64_t id) {
  if (set_.count(id) != 0) {
    return false;
  }
  order_.push_back(id);
  set_.insert(id);
  while (order_.size() > capacity_) {
    set_.erase(order_.front());
    order_.pop_front();
  }
  return true;
}

std::uint64_t RefusalLog::admit(const Line& line, double now_s) {
  const std::string kind = line.console + '|' + line.topic + '|' + line.code;
  auto it = kinds_.find(kind);
  if (it == kinds_.end()) {
    if (kinds_.size() >= max_kinds_) {
      kinds_.clear();  // a flood of kinds: start again rather than grow
    }
    Entry e;
    e.last_line_s = now_s;
    e.held = line;
    e.held.count = 0;
    kinds_.emplace(kind, std::move(e));
    return line.count;
  }
  Entry& e = it->second;
  const std::uint64_t held = e.held.count + line.count;
  e.held = line;
  if (now_s - e.last_line_s < period_s_) {
    e.held.count = held;
    return 0;
  }
  e.held.count = 0;
  e.last_line_s = now_s;
  return held;
}

std::vector<RefusalLog::Line> RefusalLog::flush(double now_s) {
  std::vector<Line> out;
  for (auto& [kind, e] : kinds_) {
    if (e.held.count > 0 && now_s - e.last_line_s >= period_s_) {
      out.push_back(e.held);
      e.held.count = 0;
      e.last_line_s = now_s;
    }
  }
  return out;
}

void Refusals::refuse(double log_t, double now_s, RefusalLog::Line line,
                      const std::string& participant, std::uint64_t goal_id) {
  commands_ += line.count;
  if (line.topic == "clickgo/cmd_goal") {
    goals_ += line.count;
  }
  last_ = line.code;
  pending_ = {line.code, line.message, participant};
  line.count = rate_.admit(line, now_s);
  if (line.count > 0) {  // else said less than a second ago: counted, reported later
    write(log_t, line, goal_id);
  }
}

void Refusals::flush(double log_t, double now_s) {
  for (const auto& line : rate_.flush(now_s)) {
    write(log_t, line, 0);
  }
}

void Refusals::write(double log_t, const RefusalLog::Line& line, std::uint64_t goal_id) {
  nlohmann::ordered_json fields{{"topic", line.topic}, {"error", line.code},
                                {"message", line.message}, {"console", line.console}};
  if (line.count > 1) {
    fields["count"] = line.count;
  }
  log_.write(log_t, "command_refused", fields);
  if (line.topic == "clickgo/cmd_goal") {
    log_.write(log_t, "goal_refused",
               {{"error", line.code}, {"message", line.message}, {"goal_id", goal_id},
                {"console", line.console}});
  }
}

}  // namespace clickgo::service::detail
