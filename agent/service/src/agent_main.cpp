#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <iostream>

#include "clickgo/core/config_file.hpp"
#include "clickgo/core/hardware_config.hpp"
#include "clickgo/core/robot_config.hpp"
#include "hardware_parts.hpp"
#include "clickgo/service/agent_service.hpp"
#include "clickgo/service/config_check.hpp"
#include "clickgo/transport/node.hpp"
#include "clickgo/transport/shutdown.hpp"

namespace clickgo::service {

int runAgentMain(int argc, const char* const* argv) {
  const ParsedArgs args = parseAgentArgs(argc, argv);
  if (!args.options) {
    (args.exit_code == 0 ? std::cout : std::cerr) << args.message << '\n';
    return args.exit_code;
  }
  if (args.options->check) {
    return printCheckReport(checkConfiguration(*args.options), std::cout, std::cerr);
  }
  // Stdout carries the JSON event lines: every library's human log goes to stderr.
  spdlog::set_default_logger(spdlog::stderr_color_mt("clickgo-agent"));
  transport::installShutdownHandlers();
  try {
    const AgentOptions& o = *args.options;
    // Which file a preset name or a path stood for (presets win over local files).
    std::cerr << "clickgo-agent: robot file " << o.robot_file << '\n'
              << "clickgo-agent: " << (o.hardware_file.empty() ? "world" : "hardware") << " file "
              << (o.hardware_file.empty() ? o.world_file : o.hardware_file) << '\n';
    // Every named file is refused at once if it is not a regular file of at most 1 MB (a
    // FIFO, a device, a directory, a dangling link), before the navigator's slow start-up.
    for (const std::string* f : {&o.robot_file, &o.world_file, &o.hardware_file, &o.link_file}) {
      if (!f->empty()) {
        (void)core::readConfigFile(*f);
      }
    }
    std::unique_ptr<AgentService> agent;
    if (o.hardware_file.empty()) {
      agent = std::make_unique<AgentService>(o, std::cout);
    } else {
      const core::HardwareConfig hardware = core::loadHardwareConfig(o.hardware_file);
      const core::RobotConfig robot = core::loadRobotConfig(o.robot_file);
      try {
        agent = std::make_unique<AgentService>(
            o, std::cout, detail::makeHardwareParts(hardware, robot, o));
      } catch (const DuplicateRobotError&) {
        throw;
      } catch (const core::ConfigError&) {
        throw;
      } catch (const std::exception& e) {
        std::cerr << "clickgo-agent: hardware: " << e.what() << '\n';
        return 2;
      }
    }
    agent->start();
    if (!o.hardware_file.empty()) {
      // The robot service's start-up check: every stream within 10 s, or exit 2 naming it.
      const hardware::StreamReport r = agent->waitForHardware(10.0);
      if (!r.ok) {
        std::cerr << "clickgo-agent: no " << r.missing << " from the robot within 10 s ("
                  << r.line << "); check the hardware file " << o.hardware_file << '\n';
        agent->stop();
        return 2;
      }
      std::cerr << r.line << '\n';
    }
    while (!transport::waitForShutdown(0.2)) {
    }
    agent->stop();
  } catch (const core::ConfigError& e) {
    std::cerr << "clickgo-agent: configuration error: " << e.what() << '\n';
    return 2;
  } catch (const transport::TransportError& e) {
    std::cerr << "clickgo-agent: DDS error: " << e.what() << '\n';
    return 2;
  } catch (const DuplicateRobotError& e) {
    std::cerr << "clickgo-agent: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "clickgo-agent: " << e.what() << '\n';
    return 1;
  }
  return 0;
}

}  // namespace clickgo::service
