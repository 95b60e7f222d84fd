#pragma once
// Helpers of the fuzz targets: the loaders under test read files, so each input is written
// to a file in a private scratch directory (made once per process, mkdtemp).
#include <cstddef>
#include <cstdint>
#include <string>

namespace clickgo::fuzz {

/// The scratch directory of this process (created on first use, with a copy of the Webot
/// camera file as cam.yaml so that a robot input can name a calibration that loads).
const std::string& scratchDir();

/// Writes the input to scratchDir()/name (replacing it) and returns its path.
std::string writeInput(const std::string& name, const std::uint8_t* data, std::size_t size);

}  // namespace clickgo::fuzz
