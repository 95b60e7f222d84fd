#include "refusal_log.hpp"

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

std::uint64_t RefusalLog::admit(const std::string& kind, double now_s, std::uint64_t count) {
  auto it = kinds_.find(kind);
  if (it == kinds_.end()) {
    if (kinds_.size() >= max_kinds_) {
      kinds_.clear();  // a flood of kinds: start again rather than grow
    }
    kinds_.emplace(kind, Entry{now_s, 0});
    return count;
  }
  Entry& e = it->second;
  e.held += count;
  if (now_s - e.last_line_s < period_s_) {
    return 0;
  }
  const std::uint64_t n = e.held;
  e.held = 0;
  e.last_line_s = now_s;
  return n;
}

}  // namespace clickgo::service::detail
