// Fuzz target: core::loadCameraInfo on arbitrary bytes as the file. Anything may be refused with a
// ConfigError naming file and key; any other exception, a crash, a leak, a hang or a
// sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "clickgo/core/robot_config.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = clickgo::fuzz::writeInput("input.yaml", data, size);
  try {
    (void)clickgo::core::loadCameraInfo(path);
  } catch (const clickgo::core::ConfigError&) {
  }
  return 0;
}
