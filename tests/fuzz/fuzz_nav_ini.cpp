// Fuzz target: the navigator ini as the agent reads it (agent/nav reactive_navigator.cpp):
// the capped file read, MRPT's CConfigFileMemory parse, then the same look-ups (keyExists,
// read_double, read_int, write, getContent) of the keys the navigator checks. The PTG build
// that follows in the navigator is MRPT's numerics on validated values, too slow to fuzz.
#include <mrpt/config/CConfigFileMemory.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "clickgo/core/config_file.hpp"
#include "clickgo/core/robot_config.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = clickgo::fuzz::writeInput("reactive.ini", data, size);
  std::string content;
  try {
    content = clickgo::core::readConfigFile(path);
  } catch (const clickgo::core::ConfigError&) {
    return 0;
  }
  mrpt::config::CConfigFileMemory cfg;
  try {
    cfg.setContent(content);  // as the navigator: a throw here is a ConfigError (exit 2)
  } catch (const std::exception&) {
    return 0;
  }
  const char* nav = "CAbstractPTGBasedReactive";
  const char* sys = "CReactiveNavigationSystem";
  for (const char* k : {"holonomic_method", "motion_decider_method", "ref_distance"}) {
    (void)cfg.keyExists(nav, k);
  }
  for (const char* k : {"carrot_ratio", "approach_radius_m", "target_allowed_distance_m",
                        "stuck_timeout_s", "stuck_progress_m", "clearance_margin_m"}) {
    if (cfg.keyExists("ClickGo", k)) {
      (void)cfg.read_double("ClickGo", k, 1.0);
    }
  }
  (void)cfg.read_double(nav, "ref_distance", 6.0);
  const int ptg_count = cfg.read_int(sys, "PTG_COUNT", 0);
  cfg.write(sys, "RobotModel_shape2D_xs", "0.3 -0.3 -0.3 0.3");
  cfg.write(nav, "robotMax_V_mps", 0.4);
  for (int i = 0; i < ptg_count && i < 64; ++i) {
    const std::string p = "PTG" + std::to_string(i) + "_";
    (void)cfg.keyExists(sys, p + "Type");
    (void)cfg.read_string(sys, p + "Type", "");
    cfg.write(sys, p + "v_max_mps", 0.4);
  }
  (void)cfg.getContent();
  return 0;
}
