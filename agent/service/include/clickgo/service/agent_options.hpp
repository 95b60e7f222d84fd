#pragma once
/// @file agent_options.hpp
/// @brief The clickgo-agent command line (docs/CONTRACT.md §Agent command line).

#include <cstdint>
#include <optional>
#include <string>

namespace clickgo::service {

/// @brief Everything the agent needs to start.
struct AgentOptions {
  std::string robot_file;        ///< --robot FILE (or a preset name in resources/robots)
  std::string world_file;        ///< --world FILE (or a world name in resources/worlds)
  std::string hardware_file;     ///< --hardware FILE (not supported yet)
  std::string robot_id;          ///< --robot-id ID, default: the robot's name
  int domain_id = 0;             ///< --domain N, 0..232
  std::string security_dir;      ///< --security DIR
  std::string link_file;         ///< --link FILE: link profile (empty: the LAN link)
  bool log_json = false;         ///< --log-json
  bool check = false;            ///< --check: validate the files, start nothing
  double realtime_factor = 1.0;  ///< --realtime-factor F (> 0)
  /// --sim-noise ideal|realistic (docs/CONTRACT.md §Simulator and noise profiles)
  std::string sim_noise = "ideal";
  std::uint64_t sim_seed = 1;       ///< --sim-seed S: draws the realistic noise
  std::string video_encoding = "jpeg";  ///< --video jpeg|h264 (clickgo/video)
  int video_kbps = 1000;                ///< --video-kbps N: H.264 target, 1000 bit/s
  // Not on the command line (tests, tools):
  bool loopback_only = false;
  double participant_lease_s = 2.0;
  std::string navigator_ini;  ///< empty = resources/nav/reactive.ini
  int jpeg_quality = 80;
  /// How long the agent listens for another agent announcing its robot id before it
  /// announces itself (exit 2 if one does).
  double duplicate_check_s = 1.5;
};

/// @brief Result of parsing: options, or an exit code and a message.
struct ParsedArgs {
  std::optional<AgentOptions> options;
  int exit_code = 0;    ///< 0 for --help, 2 for bad usage or unsupported options
  std::string message;  ///< help text or the error
};

/// @brief Parses argv. --hardware is refused ("not supported yet", exit 2), a domain above
/// 232 or a non-positive realtime factor too.
ParsedArgs parseAgentArgs(int argc, const char* const* argv);

/// @brief Resolves a robot, world or hardware argument. A bare name (no '/' and no .yaml or
/// .yml ending) is a preset: `<resources>/<kind>/<name>.yaml` (clickgo::core::resourceDir()) when it exists, even if a file
/// of that name is in the working directory (the preset wins; give ./name for the file).
/// Anything else, and a name with no preset, is returned unchanged (a path).
std::string resolveResource(const std::string& arg, const std::string& kind);

}  // namespace clickgo::service
