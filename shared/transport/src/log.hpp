#pragma once
/// @file log.hpp
/// @brief Internal: the transport's logger and Fast DDS's log, both on stderr (stdout may
/// carry a program's JSON event stream, e.g. clickgo-agent --log-json).

#include <spdlog/spdlog.h>

namespace clickgo::transport::detail {

/// @brief The "clickgo.transport" logger (stderr).
spdlog::logger& transportLog();
/// @brief Sends Fast DDS's own log (warnings and errors) to stderr; idempotent.
void routeFastDdsLog();

}  // namespace clickgo::transport::detail
