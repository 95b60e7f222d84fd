#include "clickgo/hardware/hardware_driver.hpp"

#include <cstdio>
#include <stdexcept>

namespace clickgo::hardware {

HardwareDriver::HardwareDriver(HardwareParts parts, const agent::Clock& clock, StaleLimits limits)
    : parts_(std::move(parts)), clock_(clock), limits_(limits) {
  if (!parts_.base || !parts_.lidar || !parts_.camera || !parts_.joints) {
    throw std::invalid_argument("HardwareDriver needs a base, a lidar, a camera and joints");
  }
}

void HardwareDriver::commandVelocity(double v_mps, double w_radps) {
  parts_.base->commandVelocity(v_mps, w_radps);
}

void HardwareDriver::commandJoints(const core::JointValues& joints_deg) {
  parts_.joints->commandJoints(joints_deg);
}

std::optional<agent::OdometrySample> HardwareDriver::latestOdometry() {
  return parts_.base->latestOdometry();
}

std::optional<agent::LidarScan> HardwareDriver::takeScan() {
  return parts_.lidar->takeScan();
}

std::optional<agent::CameraFrame> HardwareDriver::takeFrame() {
  auto f = parts_.camera->takeFrame();
  if (f && f->joints_deg.empty()) {
    f->joints_deg = parts_.joints->joints();
  }
  return f;
}

core::JointValues HardwareDriver::joints() const {
  return parts_.joints->joints();
}

bool HardwareDriver::stale(const agent::StreamStats& s, double limit_s) const {
  return !s.last_local_s || clock_.now_s() - *s.last_local_s >= limit_s;
}

bool HardwareDriver::odometryStale() const {
  return stale(parts_.base->odometryStats(), limits_.odometry_s);
}
bool HardwareDriver::lidarStale() const {
  return stale(parts_.lidar->stats(), limits_.lidar_s);
}
bool HardwareDriver::cameraStale() const {
  return stale(parts_.camera->stats(), limits_.camera_s);
}

StreamReport HardwareDriver::report() const {
  StreamReport r;
  const agent::StreamStats odom = parts_.base->odometryStats();
  const agent::StreamStats scan = parts_.lidar->stats();
  const agent::StreamStats cam = parts_.camera->stats();
  r.odom_hz = odom.rate_hz;
  r.scan_hz = scan.rate_hz;
  r.camera_fps = cam.rate_hz;
  r.camera_width_px = cam.width_px;
  r.camera_height_px = cam.height_px;
  char line[160];
  std::snprintf(line, sizeof(line), "odom %.1f Hz, scan %.1f Hz, camera %.1f fps %dx%d",
                odom.rate_hz, scan.rate_hz, cam.rate_hz, cam.width_px, cam.height_px);
  r.line = line;
  if (odom.samples < 2 || stale(odom, limits_.odometry_s)) {
    r.missing = "odometry";
  } else if (scan.samples < 2 || stale(scan, limits_.lidar_s)) {
    r.missing = "scan";
  } else if (cam.samples < 2 || cam.width_px <= 0 || stale(cam, limits_.camera_s)) {
    r.missing = "camera";
  }
  r.ok = r.missing.empty();
  return r;
}

}  // namespace clickgo::hardware
