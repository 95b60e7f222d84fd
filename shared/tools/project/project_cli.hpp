#pragma once
/// @file project_cli.hpp
/// @brief The clickgo-project command (docs/CONTRACT.md §Project command line) as a library,
/// so tests can run it in-process.

#include <cstdint>
#include <cstdio>

#include "clickgo/core/projection.hpp"

namespace clickgo::tools {

/// @brief Exit codes of clickgo-project.
enum ExitCode : int {
  kExitOk = 0,       ///< projected
  kExitUsage = 2,    ///< bad usage or configuration
  kExitRefused = 3,  ///< the point was refused (JSON says why)
};

/// @brief Runs clickgo-project with the given arguments and streams; returns the exit code.
int runProjectCli(int argc, char** argv, std::FILE* in, std::FILE* out, std::FILE* err);

/// @brief What a --batch run did.
struct BatchStats {
  std::uint64_t lines = 0;      ///< input lines (one output line each)
  std::uint64_t projected = 0;  ///< lines written as "x y"
  std::uint64_t refused = 0;    ///< well-formed lines refused (written as "nan nan")
  std::uint64_t malformed = 0;  ///< lines that are not "u v" (written as "nan nan")
};

/// @brief Reads "u v" lines from `in`, writes "x y" lines (6 decimals, metres) or "nan nan"
/// to `out`; malformed lines get a warning with their line number on `err` (the first
/// `max_warnings`, then a count). One output line per input line, in order.
BatchStats runBatch(const core::Projector& projector, std::FILE* in, std::FILE* out, std::FILE* err,
                    std::uint64_t max_warnings = 100);

}  // namespace clickgo::tools
