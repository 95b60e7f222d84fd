#include "project_cli.hpp"

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "clickgo/core/robot_config.hpp"
#include "clickgo/core/version.hpp"

namespace clickgo::tools {
namespace {

using Json = nlohmann::ordered_json;

void printJson(std::FILE* out, const Json& j) {
  const std::string s = j.dump();
  std::fprintf(out, "%s\n", s.c_str());
  std::fflush(out);
}

/// Prints {"ok": false, "error": code, "message": sentence}; returns kExitRefused.
int printRefusal(std::FILE* out, core::Refusal refusal, double max_range_m) {
  printJson(out, Json{{"ok", false},
                      {"error", std::string(core::refusalCode(refusal))},
                      {"message", core::refusalMessage(refusal, max_range_m)}});
  return kExitRefused;
}

/// Parses NAME=DEG; false with a reason on failure.
bool parseJoint(const std::string& text, std::string& name, double& deg, std::string& why) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    why = "expected NAME=DEG";
    return false;
  }
  name = text.substr(0, eq);
  const char* b = text.data() + eq + 1;
  const char* e = text.data() + text.size();
  if (b < e && *b == '+') {
    ++b;
  }
  const auto r = std::from_chars(b, e, deg);
  if (b == e || r.ec != std::errc() || r.ptr != e || !std::isfinite(deg)) {
    why = "'" + text.substr(eq + 1) + "' is not a finite number of degrees";
    return false;
  }
  return true;
}

}  // namespace

int runProjectCli(int argc, char** argv, std::FILE* in, std::FILE* out, std::FILE* err) {
  CLI::App app{
      "clickgo-project: pixel -> floor and floor -> pixel through a robot's camera model and "
      "kinematic chain (docs/CONTRACT.md §Geometry). Exit codes: 0 ok, 3 refused, 2 bad usage "
      "or configuration.",
      "clickgo-project"};
  app.set_version_flag("--version", clickgo::core::versionLine("clickgo-project"));
  std::string robot_file;
  std::vector<std::string> joint_args;
  std::vector<double> pixel;
  std::vector<double> ground;
  bool batch = false;
  app.add_option("--robot", robot_file, "robot YAML file (docs/CONTRACT.md §Robot file)")
      ->required();
  app.add_option("--joint", joint_args, "camera joint value NAME=DEG (repeatable)")
      ->take_all()
      ->allow_extra_args(false);
  auto* pixel_opt =
      app.add_option("--pixel", pixel, "pixel U V -> floor point (JSON)")->expected(2);
  auto* ground_opt =
      app.add_option("--ground", ground, "floor point X Y (m, base frame) -> pixel (JSON)")
          ->expected(2);
  auto* batch_opt =
      app.add_flag("--batch", batch, "read \"u v\" lines on stdin, write \"x y\" lines");
  pixel_opt->excludes(ground_opt)->excludes(batch_opt);
  ground_opt->excludes(batch_opt);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fprintf(out, "%s", app.help().c_str());
    return kExitOk;
  } catch (const CLI::CallForVersion& e) {
    std::fprintf(out, "%s\n", e.what());
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    std::fprintf(err, "clickgo-project: %s\n", e.what());
    std::fprintf(err, "Run with --help for usage.\n");
    return kExitUsage;
  }
  const int modes = (pixel_opt->count() > 0) + (ground_opt->count() > 0) + (batch ? 1 : 0);
  if (modes != 1) {
    std::fprintf(err, "clickgo-project: give exactly one of --pixel U V, --ground X Y, --batch\n");
    return kExitUsage;
  }

  core::RobotConfig cfg;
  try {
    cfg = core::loadRobotConfig(robot_file);
  } catch (const core::ConfigError& e) {
    std::fprintf(err, "clickgo-project: configuration error: %s\n", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(err, "clickgo-project: cannot read %s: %s\n", robot_file.c_str(), e.what());
    return kExitUsage;
  }

  core::JointValues joints = cfg.joints_deg;
  for (const auto& arg : joint_args) {
    std::string name;
    double deg = 0.0;
    std::string why;
    if (!parseJoint(arg, name, deg, why)) {
      std::fprintf(err, "clickgo-project: --joint %s: %s\n", arg.c_str(), why.c_str());
      return kExitUsage;
    }
    const auto lim = cfg.joint_limits_deg.find(name);
    if (lim == cfg.joint_limits_deg.end()) {
      std::string known;
      for (const auto& [n, l] : cfg.joint_limits_deg) {
        known += (known.empty() ? "" : ", ") + n;
      }
      std::fprintf(err, "clickgo-project: --joint %s: unknown joint '%s' (robot has: %s)\n",
                   arg.c_str(), name.c_str(), known.empty() ? "none" : known.c_str());
      return kExitUsage;
    }
    if (deg < lim->second.first || deg > lim->second.second) {
      std::fprintf(err,
                   "clickgo-project: warning: --joint %s is outside the limits [%g, %g]; "
                   "projecting with it as given\n",
                   arg.c_str(), lim->second.first, lim->second.second);
    }
    joints[name] = deg;
  }

  const core::CameraRig rig = cfg.rig();
  const core::Projector projector(rig.camera(), rig.baseToOptical(joints), cfg.max_range_m);
  if (batch) {
    runBatch(projector, in, out, err);
    return kExitOk;
  }
  if (pixel_opt->count() > 0) {
    const core::FloorHit hit = projector.pixelToFloor(core::Pixel{pixel[0], pixel[1]});
    if (hit.ok()) {
      printJson(out, Json{{"ok", true}, {"x", hit.point_m.x()}, {"y", hit.point_m.y()}});
      return kExitOk;
    }
    return printRefusal(out, hit.refusal, cfg.max_range_m);
  }
  const core::PixelHit hit = projector.floorToPixel(Eigen::Vector2d(ground[0], ground[1]));
  if (hit.ok()) {
    printJson(out, Json{{"ok", true}, {"u", hit.pixel.u}, {"v", hit.pixel.v}});
    return kExitOk;
  }
  return printRefusal(out, hit.refusal, cfg.max_range_m);
}

}  // namespace clickgo::tools
