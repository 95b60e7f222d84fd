#include "clickgo/hw/rplidar_source.hpp"

#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <mrpt/core/Clock.h>
#include <mrpt/hwdrivers/CRoboPeakLidar.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <stdexcept>

namespace clickgo::hw {

namespace {

double systemNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

/// CRoboPeakLidar keeps the baud rate in a protected member with no setter.
class BaudRoboPeakLidar : public mrpt::hwdrivers::CRoboPeakLidar {
 public:
  void setBaudRate(int baud) { m_com_port_baudrate = baud; }
  int baudRate() const { return m_com_port_baudrate; }
};

}  // namespace

struct RplidarSource::Impl {
  BaudRoboPeakLidar lidar;
  bool started = false;
};

RplidarSource::RplidarSource(RplidarOptions options)
    : options_(std::move(options)), impl_(std::make_unique<Impl>()) {
  impl_->lidar.setVerbosityLevel(mrpt::system::LVL_ERROR);
}

RplidarSource::~RplidarSource() { stop(); }

void RplidarSource::start() {
  const std::string& port = options_.port;
  if (impl_->started) throw std::runtime_error("RplidarSource: already started on " + port);
  struct stat st {};
  if (::stat(port.c_str(), &st) != 0) {
    throw std::runtime_error("RplidarSource: cannot open serial port '" + port +
                             "': " + std::strerror(errno));
  }
  if (!S_ISCHR(st.st_mode)) {
    throw std::runtime_error("RplidarSource: '" + port + "' is not a serial device");
  }
  if (options_.baud <= 0) {
    throw std::runtime_error("RplidarSource: bad baud rate " + std::to_string(options_.baud) +
                             " for " + port);
  }
  impl_->lidar.setSerialPort(port);
  impl_->lidar.setBaudRate(options_.baud);
  try {
    impl_->lidar.initialize();  // connect, device info, health, scan, motor on
  } catch (const std::exception& e) {
    impl_->lidar.turnOff();
    impl_->lidar.disconnect();
    throw std::runtime_error("RplidarSource: no RPLidar answering on '" + port + "' at " +
                             std::to_string(options_.baud) + " baud (" + e.what() + ")");
  }
  impl_->started = true;
  running_ = true;
  thread_ = std::thread([this] { run(); });
}

void RplidarSource::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
  if (impl_ && impl_->started) {
    impl_->lidar.turnOff();  // scan stop, motor off
    impl_->lidar.disconnect();
    impl_->started = false;
  }
}

namespace {

agent::LidarScan convertScan(const mrpt::obs::CObservation2DRangeScan& obs,
                             const RplidarOptions& options, double stamp_s) {
  agent::LidarScan scan;
  scan.stamp_s = stamp_s;
  scan.range_max_m = options.range_max_m;
  scan.sensor_pose = options.sensor_pose;
  scan.sensor_z_m = options.sensor_z_m;
  const std::size_t n = obs.getScanSize();
  scan.ranges_m.assign(n, std::numeric_limits<float>::quiet_NaN());
  if (n == 0) return scan;
  // Bin k holds raw device angles [k, k+1) * w (w = kMrptRawDegPerBin, clockwise from the
  // device's 0 mark); MRPT's frame (aperture 2 pi, rightToLeft = false: clockwise, bin 0 at
  // +pi) puts raw angle theta at pi - theta. Beam j of the LidarScan is bin n-1-j, so the
  // scan runs counter-clockwise with a positive increment.
  const double w = kMrptRawDegPerBin * M_PI / 180.0;
  const double dir = obs.rightToLeft ? 1.0 : -1.0;  // +1: bins already counter-clockwise
  const double bin0 = obs.rightToLeft ? -M_PI + 0.5 * w : M_PI - 0.5 * w;  // centre of bin 0
  if (dir < 0) {
    scan.angle_min_rad = bin0 - static_cast<double>(n - 1) * w;
    scan.angle_increment_rad = w;
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t k = n - 1 - j;
      if (obs.getScanRangeValidity(k)) scan.ranges_m[j] = obs.getScanRange(k);
    }
  } else {
    scan.angle_min_rad = bin0;
    scan.angle_increment_rad = w;
    for (std::size_t k = 0; k < n; ++k) {
      if (obs.getScanRangeValidity(k)) scan.ranges_m[k] = obs.getScanRange(k);
    }
  }
  for (float& r : scan.ranges_m) {
    if (!(std::isfinite(r) && r > 0.0f)) r = std::numeric_limits<float>::quiet_NaN();
  }
  return scan;
}

}  // namespace

void RplidarSource::run() {
  while (running_) {
    bool there = false;
    bool hw_error = false;
    mrpt::obs::CObservation2DRangeScan obs;
    try {
      impl_->lidar.doProcessSimple(there, obs, hw_error);
    } catch (const std::exception&) {
      hw_error = true;
    }
    if (!running_) break;
    if (there) {
      double stamp = mrpt::Clock::toDouble(obs.timestamp);
      const double now = systemNow();
      if (!std::isfinite(stamp) || stamp <= 0.0 || stamp > now + 1.0) stamp = now;
      agent::LidarScan scan = convertScan(obs, options_, stamp);
      std::lock_guard<std::mutex> lock(mutex_);
      if (latest_) ++counters_.dropped;
      latest_ = std::move(scan);
      ++counters_.scans;
      arrivals_.push_back(now);
      while (arrivals_.size() > 2 && now - arrivals_.front() > 1.5) arrivals_.pop_front();
      last_local_s_ = now;
    } else {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (hw_error) {
          ++counters_.hardware_errors;
        } else {
          ++counters_.empty_waits;
        }
      }
      // The driver reconnects on the next call; do not spin on a dead port.
      for (int i = 0; i < 10 && running_; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
  }
}

std::optional<agent::LidarScan> RplidarSource::takeScan() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<agent::LidarScan> out = std::move(latest_);
  latest_.reset();
  return out;
}

agent::StreamStats RplidarSource::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  agent::StreamStats s;
  s.samples = counters_.scans;
  s.last_local_s = last_local_s_;
  if (arrivals_.size() >= 2 && arrivals_.back() > arrivals_.front()) {
    s.rate_hz = static_cast<double>(arrivals_.size() - 1) /
                (arrivals_.back() - arrivals_.front());
  }
  return s;
}

RplidarCounters RplidarSource::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

}  // namespace clickgo::hw
