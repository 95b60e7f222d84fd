/// @file sim_snapshot.cpp
/// @brief Saves the simulator's camera frame at a world's start as a PNG.
///
/// Usage: clickgo-sim-snapshot ROBOT_FILE WORLD_FILE OUT.png [SECONDS]
/// (SECONDS: advance the simulation first, e.g. to see a mover elsewhere).

#include <cstdlib>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "clickgo/core/robot_config.hpp"
#include "clickgo/sim/simulator.hpp"

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: clickgo-sim-snapshot ROBOT_FILE WORLD_FILE OUT.png [SECONDS]\n";
    return 2;
  }
  try {
    clickgo::sim::Simulator sim(clickgo::sim::loadWorld(argv[2]),
                                clickgo::core::loadRobotConfig(argv[1]), {});
    if (argc > 4) {
      sim.step(std::atof(argv[4]));
    }
    const cv::Mat img = sim.renderNow();
    if (!cv::imwrite(argv[3], img)) {
      std::cerr << "cannot write " << argv[3] << "\n";
      return 1;
    }
    if (sim.world().has_goal) {
      const auto px = sim.truePixelOf({sim.world().goal.x_m, sim.world().goal.y_m});
      if (px) {
        std::cout << "goal at pixel " << px->u << " " << px->v << "\n";
      } else {
        std::cout << "goal not in view\n";
      }
    }
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  return 0;
}
