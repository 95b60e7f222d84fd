// clickgo-calibrate: camera calibration from checkerboard pictures, writing camera_info (SPEC §1).
#include <cstdio>

#include "calibrate_cli.hpp"

int main(int argc, char** argv) {
  return clickgo::tools::runCalibrateCli(argc, argv, stdout, stderr);
}
