/// @file log.cpp
/// @brief See log.hpp.

#include "log.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <cstdlib>
#include <cstring>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <memory>
#include <mutex>

namespace clickgo::transport::detail {

spdlog::logger& transportLog() {
  static const std::shared_ptr<spdlog::logger> logger = std::make_shared<spdlog::logger>(
      "clickgo.transport", std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
  return *logger;
}

void routeFastDdsLog() {
  static std::once_flag once;
  std::call_once(once, [] {
    namespace dds = eprosima::fastdds::dds;
    auto consumer = std::make_unique<dds::StdoutErrConsumer>();
    consumer->stderr_threshold(dds::Log::Kind::Info);  // everything it prints goes to stderr
    dds::Log::ClearConsumers();
    dds::Log::RegisterConsumer(std::move(consumer));
    // Fast DDS warns about recoverable conditions an operator cannot act on (a busy reader's
    // shared-memory buffer reused, a dead process's port reset). Errors only by default;
    // CLICKGO_DDS_LOG=warning or =info shows more.
    const char* level = std::getenv("CLICKGO_DDS_LOG");
    dds::Log::Kind kind = dds::Log::Kind::Error;
    if (level != nullptr && std::strcmp(level, "warning") == 0) {
      kind = dds::Log::Kind::Warning;
    } else if (level != nullptr && std::strcmp(level, "info") == 0) {
      kind = dds::Log::Kind::Info;
    }
    dds::Log::SetVerbosity(kind);
  });
}

}  // namespace clickgo::transport::detail
