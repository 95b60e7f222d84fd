#pragma once
// Helpers of the clickgo-calibrate tests: scratch folders, pictures on disk, the real binary.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "board_render.hpp"
#include "temp_dir.hpp"

namespace clickgo::test {

using test_support::TempDir;

std::string readFile(const std::string& path);

/// Renders one picture per pose into dir as view_NN.png; returns the paths in order.
std::vector<std::string> writeViews(const TempDir& dir, const BoardRenderer& renderer,
                                    const tools::BoardSpec& board,
                                    const std::vector<BoardPose>& poses, double noise_gray = 0.0,
                                    const std::string& prefix = "view");

struct RunResult {
  int code = -1;
  std::string out;
  std::string err;
};

/// Runs the clickgo-calibrate binary with `args` (already quoted) plus the image paths.
RunResult runCalibrate(const TempDir& dir, const std::string& args,
                       const std::vector<std::string>& images = {});

/// Runs clickgo-calibrate's library entry point in this process (fast; for usage errors).
RunResult runCalibrateInProcess(const std::vector<std::string>& args);

/// All paths, each single-quoted, space-separated.
std::string quoted(const std::vector<std::string>& paths);

}  // namespace clickgo::test
