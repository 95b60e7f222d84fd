// clickgo-test-console DOMAIN ROBOT_ID [V W]: a console stand-in that sends heartbeats (and a
// joystick stream when V W are given) until it is killed. Prints "ready" once started.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "clickgo/service/console_client.hpp"

int main(int argc, char** argv) {
  if (argc != 3 && argc != 5) {
    std::fprintf(stderr, "usage: clickgo-test-console DOMAIN ROBOT_ID [V W]\n");
    return 2;
  }
  clickgo::service::ConsoleClientOptions o;
  o.domain_id = std::atoi(argv[1]);
  o.robot_id = argv[2];
  o.client_id = "test-console-process";
  o.loopback_only = true;
  o.lease_duration_s = 1.0;
  clickgo::service::ConsoleClient client(o);
  if (argc == 5) {
    client.startJoystick(std::atof(argv[3]), std::atof(argv[4]));
  }
  std::printf("ready\n");
  std::fflush(stdout);
  while (true) {
    std::this_thread::sleep_for(std::chrono::seconds(1));
  }
}
