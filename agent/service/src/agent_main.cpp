#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <iostream>

#include "clickgo/core/robot_config.hpp"
#include "clickgo/service/agent_service.hpp"
#include "clickgo/transport/node.hpp"
#include "clickgo/transport/shutdown.hpp"

namespace clickgo::service {

int runAgentMain(int argc, const char* const* argv) {
  const ParsedArgs args = parseAgentArgs(argc, argv);
  if (!args.options) {
    (args.exit_code == 0 ? std::cout : std::cerr) << args.message << '\n';
    return args.exit_code;
  }
  // Stdout carries the JSON event lines: every library's human log goes to stderr.
  spdlog::set_default_logger(spdlog::stderr_color_mt("clickgo-agent"));
  transport::installShutdownHandlers();
  try {
    AgentService agent(*args.options, std::cout);
    agent.start();
    while (!transport::waitForShutdown(0.2)) {
    }
    agent.stop();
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
