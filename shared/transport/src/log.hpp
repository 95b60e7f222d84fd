#pragma once
/// @file log.hpp
/// @brief Internal: the transport's logger, on stderr (stdout may carry a program's JSON event
/// stream, e.g. clickgo-agent --log-json; Fast DDS's own log: clickgo/fastdds/process.hpp).

#include <spdlog/spdlog.h>

namespace clickgo::transport::detail {

/// @brief The "clickgo.transport" logger (stderr).
spdlog::logger& transportLog();

}  // namespace clickgo::transport::detail
