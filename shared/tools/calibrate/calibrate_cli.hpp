#pragma once
/// @file calibrate_cli.hpp
/// @brief The clickgo-calibrate command as a library, so tests can run it in-process.

#include <cstdio>

namespace clickgo::tools {

/// @brief Exit codes of clickgo-calibrate (as clickgo-project: 0 ok, 2 bad usage or input).
enum CalibrateExit : int {
  kCalibrateOk = 0,     ///< calibrated and written (warnings may have been printed)
  kCalibrateFail = 1,   ///< the output could not be written or did not read back
  kCalibrateUsage = 2,  ///< bad usage, unreadable or unusable images, degenerate result
};

/// @brief Runs clickgo-calibrate with the given arguments; returns the exit code.
///
/// The camera_info YAML goes to --out or `out`, the --json summary to its file or (`-`) to
/// `out`. The human report goes to `out` unless the YAML or the JSON does, then to `err`;
/// warnings and refusals always go to `err` ("clickgo-calibrate: warning|error: ...").
int runCalibrateCli(int argc, char** argv, std::FILE* out, std::FILE* err);

}  // namespace clickgo::tools
