#pragma once
/// @file shutdown.hpp
/// @brief SIGINT/SIGTERM handling for the programs: the handler only sets a flag.

namespace clickgo::transport {

/// Installs SIGINT and SIGTERM handlers (idempotent). The first signal sets the flag and puts
/// the default actions back, so a second one ends a process whose teardown hangs.
void installShutdownHandlers();
/// True once SIGINT or SIGTERM arrived (or requestShutdown() was called).
bool shutdownRequested();
void requestShutdown();
/// Sleeps up to timeout_s, returning early (true) when shutdown is requested.
bool waitForShutdown(double timeout_s);

}  // namespace clickgo::transport
