// clickgo-agent: the robot service (docs/CONTRACT.md §Agent command line). All logic lives in
// clickgo::agent_service.
#include "clickgo/service/agent_service.hpp"

int main(int argc, char** argv) {
  return clickgo::service::runAgentMain(argc, argv);
}
