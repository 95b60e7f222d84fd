/// @file transport_peer.cpp
/// @brief Test helper process: an "agent" that announces itself and a "console" stream of
/// joystick commands, until SIGINT/SIGTERM (clean stop) or SIGKILL (crash).
///
/// Usage: transport_peer DOMAIN ROBOT_ID. Prints "ready" once both writers are matched.

#include <cstdio>
#include <cstdlib>
#include <string>

#include "clickgo/transport/node.hpp"
#include "clickgo/transport/shutdown.hpp"

int main(int argc, char** argv) {
  using namespace clickgo::transport;
  if (argc != 3) {
    std::fprintf(stderr, "usage: transport_peer DOMAIN ROBOT_ID\n");
    return 2;
  }
  installShutdownHandlers();
  try {
    NodeOptions o;
    o.domain_id = std::atoi(argv[1]);
    o.robot_id = argv[2];
    o.participant_name = "peer";
    o.loopback_only = true;
    Node node(o);
    auto announcer = node.createWriter<RobotAnnouncement>();
    auto cmd = node.createWriter<CmdVelocity>();
    announcer->write(RobotAnnouncement{o.robot_id, "peer", "test", {"sim"}});
    bool ready = false;
    std::uint64_t seq = 0;
    while (!waitForShutdown(0.05)) {  // 20 Hz
      cmd->write(CmdVelocity{0.0, seq++, 0.1, 0.0, true});
      if (!ready && announcer->matchedReaders() > 0 && cmd->matchedReaders() > 0) {
        ready = true;
        std::printf("ready\n");
        std::fflush(stdout);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "transport_peer: %s\n", e.what());
    return 1;
  }
  return 0;  // the Node was destroyed above: entities, then the participant
}
