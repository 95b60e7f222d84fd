#include "clickgo/service/agent_options.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>

#include "clickgo/core/resources.hpp"
#include "clickgo/core/version.hpp"

namespace clickgo::service {

std::string resolveResource(const std::string& arg, const std::string& kind) {
  namespace fs = std::filesystem;
  // A bare name (no '/', no .yaml/.yml ending) is a preset name and the preset wins over a
  // file of that name in the working directory: what the user typed to mean a shipped robot
  // must not become whatever file another user or a download left in the current directory.
  // Anything with a '/' or a YAML ending is a path, taken as given (./webot for a local file).
  auto endsWith = [&arg](const std::string& tail) {
    return arg.size() >= tail.size() &&
           arg.compare(arg.size() - tail.size(), tail.size(), tail) == 0;
  };
  if (arg.empty() || arg.find('/') != std::string::npos || endsWith(".yaml") || endsWith(".yml")) {
    return arg;
  }
  std::error_code ec;
  const fs::path candidate = fs::path(core::resourceDir()) / kind / (arg + ".yaml");
  if (fs::exists(candidate, ec)) {
    return candidate.string();
  }
  return arg;  // no such preset: a file of that name (the loader refuses it if there is none)
}

ParsedArgs parseAgentArgs(int argc, const char* const* argv) {
  ParsedArgs result;
  AgentOptions o;
  CLI::App app{"clickgo-agent: the ClickGo robot service (simulator or hardware)", "clickgo-agent"};
  app.set_version_flag("--version", clickgo::core::versionLine("clickgo-agent"));
  app.add_option("--robot", o.robot_file, "Robot file (YAML, docs/CONTRACT.md §Robot file)")
      ->required();
  auto* world = app.add_option("--world", o.world_file, "World file: run the built-in simulator");
  auto* hardware = app.add_option("--hardware", o.hardware_file, "Hardware file: a real robot");
  world->excludes(hardware);
  hardware->excludes(world);
  app.add_option("--robot-id", o.robot_id, "Robot id (DDS partition); default: robot name");
  app.add_option("--domain", o.domain_id, "DDS domain id (0..232)")->check(CLI::Range(0, 232));
  app.add_option("--security", o.security_dir, "DDS Security directory");
  app.add_option("--link", o.link_file,
                 "Link profile (YAML, see resources/links): TCP/TLS or a discovery server for "
                 "the internet; default: the LAN (UDP, multicast)");
  app.add_flag("--log-json", o.log_json, "One JSON object per line on stdout for each event");
  app.add_flag("--check", o.check,
               "Read and validate every configuration file of this command line (robot, "
               "camera, world or hardware, navigator, link, security), report, exit 0 or 2; "
               "starts no DDS");
  app.add_option("--realtime-factor", o.realtime_factor, "Simulation speed (1 = real time)")
      ->check(CLI::PositiveNumber);
  app.add_option("--sim-noise", o.sim_noise,
                 "Simulator noise: ideal (default) or realistic (camera calibration, joint, "
                 "odometry and lidar errors of docs/CONTRACT.md §Simulator and noise profiles, as "
                 "clickgo-bench --noise realistic)")
      ->check(CLI::IsMember({"ideal", "realistic"}));
  app.add_option("--sim-seed", o.sim_seed, "Seed of the realistic simulator noise (default 1)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--video", o.video_encoding,
                 "Video codec of clickgo/video: jpeg (default, for a LAN) or h264 (low-latency "
                 "H.264 for a slow link; the agent fits its bitrate to what the consoles report)")
      ->check(CLI::IsMember({"jpeg", "h264"}));
  app.add_option("--video-kbps", o.video_kbps,
                 "H.264 target bitrate in kbit/s (1000 bit/s), 100..20000 (default 1000)")
      ->check(CLI::Range(100, 20000));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    result.message = app.help();
    result.exit_code = 0;
    return result;
  } catch (const CLI::CallForVersion& e) {
    result.message = e.what();
    result.exit_code = 0;
    return result;
  } catch (const CLI::ParseError& e) {
    result.message = std::string(e.what()) + "\nRun with --help for more information.";
    result.exit_code = 2;
    return result;
  }
  if (!o.hardware_file.empty()) {
    o.hardware_file = resolveResource(o.hardware_file, "hardware");
  } else if (o.world_file.empty()) {
    result.message = "one of --world FILE or --hardware FILE is required";
    result.exit_code = 2;
    return result;
  }
  if (!std::isfinite(o.realtime_factor) || o.realtime_factor <= 0.0) {
    result.message = "--realtime-factor must be a positive number";
    result.exit_code = 2;
    return result;
  }
  o.robot_file = resolveResource(o.robot_file, "robots");
  o.world_file = resolveResource(o.world_file, "worlds");
  result.options = o;
  return result;
}

}  // namespace clickgo::service
