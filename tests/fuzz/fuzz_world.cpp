// Fuzz target: sim::loadWorld on arbitrary bytes as the world file (the agent's --world).
// A refusal is a ConfigError naming file and key; anything else is a finding.
#include <cstddef>
#include <cstdint>

#include "clickgo/core/robot_config.hpp"
#include "clickgo/sim/world.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = clickgo::fuzz::writeInput("world.yaml", data, size);
  try {
    (void)clickgo::sim::loadWorld(path);
  } catch (const clickgo::core::ConfigError&) {
  }
  return 0;
}
