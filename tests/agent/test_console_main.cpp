// clickgo-test-console DOMAIN ROBOT_ID [V W | click]: a console stand-in that takes control and
// sends heartbeats (and a joystick stream when V W are given, or one click on the floor ahead
// with `click`) until it is killed. Prints "ready" once started.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "clickgo/service/console_client.hpp"

int main(int argc, char** argv) {
  const bool click = argc == 4 && std::string(argv[3]) == "click";
  if (argc != 3 && argc != 5 && !click) {
    std::fprintf(stderr, "usage: clickgo-test-console DOMAIN ROBOT_ID [V W | click]\n");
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
  if (click) {
    // Once in control: the middle of the image, low down, is the floor ahead.
    clickgo::transport::VideoFrame frame;
    for (int i = 0; i < 300 && !client.inControl(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (client.waitForFrame(15.0, &frame)) {
      client.sendGoal(41, frame.frame_id, 0.5 * frame.width_px, 0.8 * frame.height_px);
    }
  }
  std::printf("ready\n");
  std::fflush(stdout);
  while (true) {
    std::this_thread::sleep_for(std::chrono::seconds(1));
  }
}
