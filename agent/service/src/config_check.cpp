#include "clickgo/service/config_check.hpp"

#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <system_error>

#include "clickgo/agent/clock.hpp"
#include "clickgo/core/hardware_config.hpp"
#include "clickgo/core/resources.hpp"
#include "clickgo/core/robot_config.hpp"
#include "clickgo/nav/controller.hpp"
#include "clickgo/sim/world.hpp"
#include "clickgo/transport/link_profile.hpp"
#include "setup.hpp"

namespace clickgo::service {
namespace {

namespace fs = std::filesystem;

/// The files a DDS Security directory must hold (the transport's list, docs/SECURITY.md).
constexpr const char* kSecurityFiles[] = {"identity_ca.pem", "cert.pem",
                                          "key.pem",         "permissions_ca.pem",
                                          "governance.p7s",  "permissions.p7s"};

/// A readable, non-empty regular file, or ConfigError naming it.
void requireReadable(const fs::path& path, const std::string& file_for_error,
                     const std::string& key) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw core::ConfigError(file_for_error, key,
                            "no file " + path.string() + " (see docs/SECURITY.md, docs/LINK.md)");
  }
  std::ifstream in(path, std::ios::binary);
  char c = 0;
  if (!in || !in.get(c)) {
    throw core::ConfigError(file_for_error, key,
                            "cannot read " + path.string() + " (empty, or no permission)");
  }
}

std::string robotSummary(const core::RobotConfig& r) {
  std::ostringstream s;
  s << "robot " << r.name << ", " << r.chain.size() << " camera links, " << r.joints_deg.size()
    << " joints, max " << r.max_speed_mps << " m/s, lidar " << r.lidar.beams << " beams";
  return s.str();
}

std::string hardwareSummary(const core::HardwareConfig& h) {
  return "base " + h.base.type + ", lidar " + h.lidar.type + ", camera " + h.camera.type +
         ", joints " + h.joints.type +
         (h.usesRos2() ? ", ROS 2 domain " + std::to_string(h.ros2.domain) : std::string());
}

std::string linkSummary(const transport::LinkProfile& p) {
  std::string s = p.transport == transport::LinkTransport::tcp ? "tcp" : "udp";
  if (p.tls.enabled) {
    s += " + tls";
  }
  switch (p.discovery.mode) {
    case transport::DiscoveryMode::simple:
      s += ", simple discovery";
      break;
    case transport::DiscoveryMode::client:
      s += ", discovery client";
      break;
    case transport::DiscoveryMode::server:
      s += ", discovery server";
      break;
  }
  return s;
}

void checkSecurity(const std::string& dir, CheckReport& report) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw core::ConfigError(dir, "--security", "not a directory");
  }
  for (const char* name : kSecurityFiles) {
    requireReadable(fs::path(dir) / name, dir, name);  // the directory, the missing file
  }
  report.files.push_back({"security", dir, "the six DDS Security files, readable"});
}

class FixedClock final : public agent::Clock {
 public:
  double now_s() const override { return 0.0; }
};

}  // namespace

CheckReport checkConfiguration(const AgentOptions& o) {
  CheckReport report;
  try {
    const core::RobotConfig robot = core::loadRobotConfig(o.robot_file);
    report.files.push_back({"robot", o.robot_file, robotSummary(robot)});
    report.files.push_back({"camera", robot.calibration_file,
                            std::to_string(robot.camera.width_px) + "x" +
                                std::to_string(robot.camera.height_px) + " px calibration"});
    if (!o.hardware_file.empty()) {
      const core::HardwareConfig hw = core::loadHardwareConfig(o.hardware_file);
      report.files.push_back({"hardware", o.hardware_file, hardwareSummary(hw)});
    } else {
      if (o.world_file.empty()) {
        throw core::ConfigError("(command line)", "--world", "--world or --hardware is needed");
      }
      const sim::World world = sim::loadWorld(o.world_file);
      report.files.push_back(
          {"world", o.world_file,
           "world " + world.name + ", " + std::to_string(world.obstacles.size()) + " obstacles"});
    }
    // The navigator exactly as the agent's control cycle builds it (MRPT, no DDS).
    nav::ControllerConfig nc = detail::cycleConfig(o, robot).controller;
    if (nc.navigator_ini.empty()) {
      nc.navigator_ini = core::resourcePath("nav/reactive.ini");
    }
    const FixedClock clock;
    { const nav::Controller controller(clock, robot, nc); }
    report.files.push_back({"navigator", nc.navigator_ini, "MRPT reactive navigator built"});
    if (!o.link_file.empty()) {
      const transport::LinkProfile link = transport::loadLinkProfile(o.link_file);
      report.files.push_back({"link", o.link_file, linkSummary(link)});
      for (const std::string& f : {link.tls.ca_file, link.tls.cert_file, link.tls.key_file}) {
        if (link.tls.enabled && !f.empty()) {
          requireReadable(f, o.link_file, "tls");
          report.files.push_back({"link", f, "TLS file, readable"});
        }
      }
    }
    if (!o.security_dir.empty()) {
      checkSecurity(o.security_dir, report);
    }
    report.ok = true;
  } catch (const core::ConfigError& e) {
    report.error_file = e.file();
    report.error_key = e.key();
    report.error = e.what();
  } catch (const std::exception& e) {
    report.error = e.what();
  }
  return report;
}

int printCheckReport(const CheckReport& report, std::ostream& out, std::ostream& err) {
  for (const CheckedFile& f : report.files) {
    out << "clickgo-agent --check: " << f.kind << " " << f.path << ": " << f.summary << '\n';
  }
  if (!report.ok) {
    err << "clickgo-agent --check: configuration error: " << report.error << '\n';
    return 2;
  }
  out << "clickgo-agent --check: ok (" << report.files.size() << " files)\n";
  return 0;
}

}  // namespace clickgo::service
