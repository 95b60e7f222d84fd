/// @file log.cpp
/// @brief See log.hpp.

#include "log.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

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
    dds::Log::SetVerbosity(dds::Log::Kind::Warning);
  });
}

}  // namespace clickgo::transport::detail
