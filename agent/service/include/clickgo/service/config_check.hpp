#pragma once
/// @file config_check.hpp
/// @brief `clickgo-agent --check`: reads and validates every configuration file the agent
/// would use with the same command line, reports what it read, and creates no DDS
/// participant (nothing is opened on the network).

#include <iosfwd>
#include <string>
#include <vector>

#include "clickgo/service/agent_options.hpp"

namespace clickgo::service {

/// @brief One file (or directory) the check read.
struct CheckedFile {
  std::string kind;     ///< robot, camera, world, hardware, navigator, link, security
  std::string path;     ///< as read
  std::string summary;  ///< what it says, in a few words
};

/// @brief The outcome of checkConfiguration().
struct CheckReport {
  bool ok = false;
  std::vector<CheckedFile> files;  ///< every file read, in order (the failing one excluded)
  std::string error_file;          ///< ok false: the file at fault
  std::string error_key;           ///< ok false: its key (may be empty: the whole file)
  std::string error;               ///< ok false: the full message (file, key, reason)
};

/// @brief Reads, as the agent would start with `o`: the robot file and its camera
/// calibration, the world (simulator) or hardware file, the navigator configuration (built
/// as the navigator builds it), the link profile (--link) and the DDS Security directory
/// (--security). Stops at the first bad file. Never throws for a bad file.
CheckReport checkConfiguration(const AgentOptions& o);

/// @brief Writes the report (one line per file read) to `out` and the error, if any, to
/// `err`; returns the exit code: 0 when every file is valid, 2 otherwise.
int printCheckReport(const CheckReport& report, std::ostream& out, std::ostream& err);

}  // namespace clickgo::service
