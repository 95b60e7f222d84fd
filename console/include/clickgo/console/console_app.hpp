#pragma once
/// @file console_app.hpp
/// @brief The whole clickgo-console program behind a thin main().

namespace clickgo::console {

/// @brief Parses SPEC §4 flags (--robot-id, --domain, --security; plus --loopback,
/// --latency-log FILE and --quit-after S for tests and figures), runs the window.
/// @return the process exit code (2 for bad usage).
int runConsole(int argc, char** argv);

}  // namespace clickgo::console
