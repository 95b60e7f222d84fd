/// @file log.cpp
/// @brief See log.hpp.

#include "log.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <memory>

namespace clickgo::transport::detail {

spdlog::logger& transportLog() {
  static const std::shared_ptr<spdlog::logger> logger = std::make_shared<spdlog::logger>(
      "clickgo.transport", std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
  return *logger;
}

}  // namespace clickgo::transport::detail
