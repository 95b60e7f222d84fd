// clickgo-calibrate: camera calibration from checkerboard pictures, writing camera_info
// (docs/CONTRACT.md §Calibrate command line).
#include <cstdio>

#include "calibrate_cli.hpp"

int main(int argc, char** argv) {
  return clickgo::tools::runCalibrateCli(argc, argv, stdout, stderr);
}
