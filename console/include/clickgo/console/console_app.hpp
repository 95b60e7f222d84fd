#pragma once
/// @file console_app.hpp
/// @brief The whole clickgo-console program behind a thin main().

namespace clickgo::console {

/// @brief Parses the flags (--robot-id, --domain, --security, --name; plus --loopback,
/// --latency-log FILE and --quit-after S for tests and figures), runs the window. Prints
/// "control: <who drives, as the window says it>" on stdout when that changes.
/// @return the process exit code (2 for bad usage).
int runConsole(int argc, char** argv);

}  // namespace clickgo::console
