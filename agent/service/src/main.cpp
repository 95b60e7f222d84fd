// clickgo-agent: the robot service (SPEC §3). All logic lives in clickgo::agent_service.
#include "clickgo/service/agent_service.hpp"

int main(int argc, char** argv) {
  return clickgo::service::runAgentMain(argc, argv);
}
