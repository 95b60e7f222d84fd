#include "json_log.hpp"

#include <cmath>
#include <iostream>

namespace clickgo::service::detail {

void EventLog::write(double t_s, const char* event, const nlohmann::ordered_json& fields) {
  nlohmann::ordered_json j;
  j["t"] = std::isfinite(t_s) ? std::round(t_s * 1000.0) / 1000.0 : 0.0;
  j["event"] = event;
  if (fields.is_object()) {
    for (const auto& [key, value] : fields.items()) {
      j[key] = value;
    }
  }
  const std::string line = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::lock_guard<std::mutex> lock(mutex_);
  if (json_) {
    out_ << line << '\n';
    out_.flush();
  } else {
    std::cerr << "clickgo-agent: " << line << '\n';
  }
}

}  // namespace clickgo::service::detail
