#include "clickgo/hw/rplidar_source.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <limits>
#include <stdexcept>
#include <vector>

#include "serial_port.hpp"

namespace clickgo::hw {

namespace {

using detail::SerialPort;

double systemNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}
double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The port failed (unplugged, hung up): close it and reopen later.
struct PortLost : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A second without a byte while scanning restarts the scan.
constexpr double kSilenceRestart_s = 1.0;
/// Reopening a lost port: every half second.
constexpr double kReconnectPeriod_s = 0.5;
/// Reader poll: how soon stop() is noticed.
constexpr double kReadTimeout_s = 0.1;
/// Revolutions whose node counts make the reference; the first ones after SCAN are not
/// delivered until there are this many to compare with.
constexpr std::size_t kCountHistory = 5;
constexpr std::size_t kCountWarmup = 3;

void sendOrThrow(SerialPort& port, const std::vector<std::uint8_t>& bytes) {
  if (!port.write(bytes))
    throw PortLost(port.lastError());
}

/// Sends a request and waits for its response; nullopt when none came within timeout_s.
/// Bytes after the response (scan nodes after SCAN's descriptor) go to *after.
/// Gives up (std::runtime_error) as soon as *abort turns true.
std::optional<std::vector<std::uint8_t>> request(SerialPort& port, const std::atomic<bool>& abort,
                                                 const std::vector<std::uint8_t>& bytes,
                                                 std::uint8_t type, std::uint32_t min_length,
                                                 double timeout_s,
                                                 std::vector<std::uint8_t>* after = nullptr) {
  sendOrThrow(port, bytes);
  rplidar::ResponseReader reader(type, min_length);
  const double deadline = steadyNow() + timeout_s;
  std::vector<std::uint8_t> buf;
  while (true) {
    const double left_s = deadline - steadyNow();
    if (left_s <= 0.0)
      return std::nullopt;
    if (abort)
      throw std::runtime_error("stopped");
    buf.clear();
    const auto status = port.read(buf, std::min(left_s, 0.05));
    if (status == SerialPort::ReadStatus::lost)
      throw PortLost(port.lastError());
    if (status != SerialPort::ReadStatus::data)
      continue;
    const std::size_t used = reader.feed(buf.data(), buf.size());
    if (reader.done()) {
      if (after)
        after->assign(buf.begin() + static_cast<std::ptrdiff_t>(used), buf.end());
      return reader.payload();
    }
  }
}

std::string hex4(int v) {
  char s[8];
  std::snprintf(s, sizeof s, "0x%04X", v & 0xFFFF);
  return s;
}

std::string describeBaud(int baud) {
  return std::to_string(baud) + " baud";
}

}  // namespace

struct RplidarSource::Impl {
  SerialPort port;
  rplidar::NodeParser parser;
  bool motor_board = false;
  bool started = false;
  std::atomic<bool> abort{false};         ///< stop(): give up waiting for the device
  std::deque<std::size_t> recent_counts;  ///< nodes of the last revolutions

  enum class Verdict { whole, incomplete, warmup };
  /// Whether a revolution is whole (see publish()); it joins the history either way.
  Verdict judge(const rplidar::Revolution& revolution, double max_gap_deg);

  /// Stops a running scan, asks info and health, starts the motor and the scan; the parser
  /// starts afresh with the bytes that followed SCAN's answer. Throws PortLost when the port
  /// fails, std::runtime_error (the reason) when the device does not do its part.
  RplidarDeviceInfo startDevice(const RplidarOptions& o) {
    sendOrThrow(port, rplidar::makeRequest(rplidar::kCmdStop));
    port.drain(0.02, 0.3);  // a scan still in flight from a previous run
    RplidarDeviceInfo dev;
    dev.baud = port.actualBaud();
    std::optional<std::vector<std::uint8_t>> info;
    for (int attempt = 0; attempt < 2 && !info; ++attempt) {
      info = request(port, abort, rplidar::makeRequest(rplidar::kCmdGetInfo), rplidar::kTypeInfo,
                     20, o.answer_timeout_s);
    }
    if (!info) {
      throw std::runtime_error("no RPLidar answering at " + describeBaud(o.baud) +
                               " (no answer to GET_INFO)");
    }
    dev.info = *rplidar::decodeDeviceInfo(*info);
    const auto health = request(port, abort, rplidar::makeRequest(rplidar::kCmdGetHealth),
                                rplidar::kTypeHealth, 3, o.answer_timeout_s);
    if (!health)
      throw std::runtime_error("the RPLidar did not answer GET_HEALTH");
    dev.health = *rplidar::decodeHealth(*health);
    if (dev.health.status >= 2) {
      // The device stopped itself (protection stop); RESET reboots it for the next try.
      (void)port.write(rplidar::makeRequest(rplidar::kCmdReset));
      throw std::runtime_error("the RPLidar reports a health error (code " +
                               hex4(dev.health.error_code) +
                               "); it was reset, power-cycle it if this persists");
    }
    const auto board = request(port, abort, rplidar::makeAccBoardFlagRequest(),
                               rplidar::kTypeAccBoardFlag, 4, std::min(o.answer_timeout_s, 0.3));
    dev.motor_board = board && ((*board)[0] & 0x1) != 0;
    motor_board = dev.motor_board;
    // Motor on: DTR low on A1-style adapters (a pty has no DTR), PWM on a motor board.
    (void)port.setDtr(false);
    if (motor_board)
      sendOrThrow(port, rplidar::makeMotorPwmRequest(o.motor_pwm));
    std::vector<std::uint8_t> after;
    const auto scan = request(port, abort, rplidar::makeRequest(rplidar::kCmdScan),
                              rplidar::kTypeScan, rplidar::kNodeBytes, o.answer_timeout_s, &after);
    if (!scan)
      throw std::runtime_error("the RPLidar did not answer SCAN");
    parser.reset();
    recent_counts.clear();
    parser.feed(after.data(), after.size(), systemNow());
    return dev;
  }

  /// STOP, motor off (PWM 0, DTR high), close. Never throws.
  void stopDevice() {
    if (!port.isOpen())
      return;
    if (port.write(rplidar::makeRequest(rplidar::kCmdStop), 0.2)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      if (motor_board)
        (void)port.write(rplidar::makeMotorPwmRequest(0), 0.2);
    }
    (void)port.setDtr(true);
    port.close();
  }
};

RplidarSource::RplidarSource(RplidarOptions options)
    : options_(std::move(options)), impl_(std::make_unique<Impl>()) {}

RplidarSource::~RplidarSource() {
  stop();
}

void RplidarSource::start() {
  const std::string& port = options_.port;
  if (impl_->started)
    throw std::runtime_error("RplidarSource: already started on " + port);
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
  if (options_.bins < 4 || options_.bins > 65536) {
    throw std::runtime_error("RplidarSource: bad number of beams " + std::to_string(options_.bins) +
                             " for " + port);
  }
  try {
    impl_->port.open(port, options_.baud);
  } catch (const std::exception& e) {
    throw std::runtime_error("RplidarSource: '" + port + "' at " + describeBaud(options_.baud) +
                             ": " + e.what());
  }
  impl_->abort = false;
  RplidarDeviceInfo dev;
  try {
    dev = impl_->startDevice(options_);
  } catch (const std::exception& e) {
    impl_->stopDevice();
    throw std::runtime_error("RplidarSource: '" + port + "': " + e.what());
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    device_ = dev;
  }
  impl_->started = true;
  connected_ = true;
  running_ = true;
  thread_ = std::thread([this] { run(); });
}

void RplidarSource::stop() {
  running_ = false;
  if (impl_)
    impl_->abort = true;
  if (thread_.joinable())
    thread_.join();
  if (impl_ && impl_->started) {
    impl_->stopDevice();
    impl_->started = false;
  }
  connected_ = false;
}

void RplidarSource::setError(const std::string& what) {
  std::lock_guard<std::mutex> lock(mutex_);
  last_error_ = "'" + options_.port + "': " + what;
}

agent::LidarScan makeLidarScan(const rplidar::Revolution& revolution, const RplidarOptions& options,
                               double stamp_s) {
  agent::LidarScan scan;
  scan.stamp_s = stamp_s;
  scan.range_max_m = options.range_max_m;
  scan.sensor_pose = options.sensor_pose;
  scan.sensor_z_m = options.sensor_z_m;
  const std::size_t bins = std::max<std::size_t>(options.bins, 1);
  scan.angle_increment_rad = 2.0 * M_PI / static_cast<double>(bins);
  scan.angle_min_rad = -M_PI + 0.5 * scan.angle_increment_rad;  // centre of beam 0
  scan.ranges_m = rplidar::binRanges(revolution.nodes, bins);
  return scan;
}

RplidarSource::Impl::Verdict RplidarSource::Impl::judge(const rplidar::Revolution& revolution,
                                                        double max_gap_deg) {
  // A revolution split by a start flag read from garbled bytes is short of nodes: compare
  // with the median count of the last few (the device's rate and speed change slowly).
  recent_counts.push_back(revolution.nodes.size());
  while (recent_counts.size() > kCountHistory)
    recent_counts.pop_front();
  if (recent_counts.size() < kCountWarmup)
    return Verdict::warmup;
  std::vector<std::size_t> sorted(recent_counts.begin(), recent_counts.end());
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const std::size_t median = sorted[sorted.size() / 2];
  if (revolution.nodes.size() * 5 < median * 4)
    return Verdict::incomplete;
  return rplidar::lostSectorDeg(revolution) <= max_gap_deg ? Verdict::whole : Verdict::incomplete;
}

void RplidarSource::publish(const rplidar::Revolution& revolution) {
  const Impl::Verdict verdict = impl_->judge(revolution, options_.max_gap_deg);
  if (verdict != Impl::Verdict::whole) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (verdict == Impl::Verdict::incomplete)
      ++counters_.incomplete;
    return;
  }
  const double now = systemNow();
  double stamp = 0.5 * (revolution.first_stamp_s + revolution.last_stamp_s);
  if (!std::isfinite(stamp) || stamp <= 0.0 || stamp > now)
    stamp = now;
  agent::LidarScan scan = makeLidarScan(revolution, options_, stamp);
  std::lock_guard<std::mutex> lock(mutex_);
  if (latest_)
    ++counters_.dropped;
  latest_ = std::move(scan);
  ++counters_.scans;
  arrivals_.push_back(now);
  while (arrivals_.size() > 2 && now - arrivals_.front() > 1.5)
    arrivals_.pop_front();
  last_local_s_ = now;
}

void RplidarSource::run() {
  std::vector<std::uint8_t> buf;
  buf.reserve(8192);
  double last_data_s = steadyNow();
  double next_reconnect_s = 0.0;
  auto lose = [this](const std::string& why) {
    impl_->port.close();
    connected_ = false;
    setError(why);
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.hardware_errors;
  };
  while (running_) {
    try {
      if (!impl_->port.isOpen()) {
        if (steadyNow() < next_reconnect_s) {
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
          continue;
        }
        next_reconnect_s = steadyNow() + kReconnectPeriod_s;
        try {
          impl_->port.open(options_.port, options_.baud);
          const RplidarDeviceInfo dev = impl_->startDevice(options_);
          {
            std::lock_guard<std::mutex> lock(mutex_);
            device_ = dev;
            ++counters_.reconnects;
          }
          connected_ = true;
          last_data_s = steadyNow();
        } catch (const std::exception& e) {
          impl_->stopDevice();
          setError(std::string("reconnecting: ") + e.what());
        }
        continue;
      }
      buf.clear();
      const auto status = impl_->port.read(buf, kReadTimeout_s);
      if (status == SerialPort::ReadStatus::lost) {
        lose(impl_->port.lastError());
        continue;
      }
      if (status == SerialPort::ReadStatus::data) {
        last_data_s = steadyNow();
        impl_->parser.feed(buf.data(), buf.size(), systemNow());
      } else if (steadyNow() - last_data_s > kSilenceRestart_s) {
        {
          std::lock_guard<std::mutex> lock(mutex_);
          ++counters_.empty_waits;
        }
        last_data_s = steadyNow();
        try {
          const RplidarDeviceInfo dev = impl_->startDevice(options_);
          std::lock_guard<std::mutex> lock(mutex_);
          device_ = dev;
        } catch (const PortLost& e) {
          lose(e.what());
          continue;
        } catch (const std::exception& e) {
          setError(std::string("silent, restarting the scan: ") + e.what());
        }
      }
      for (const rplidar::Revolution& r : impl_->parser.takeRevolutions())
        publish(r);
      const rplidar::ParserCounters& pc = impl_->parser.counters();
      std::lock_guard<std::mutex> lock(mutex_);
      counters_.nodes = pc.nodes;
      counters_.garbled_bytes = pc.garbled_bytes;
      counters_.resyncs = pc.resyncs;
    } catch (const std::exception& e) {
      try {
        lose(std::string("reader: ") + e.what());
      } catch (...) {
      }
    } catch (...) {
      try {
        lose("reader: unknown error");
      } catch (...) {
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
    s.rate_hz = static_cast<double>(arrivals_.size() - 1) / (arrivals_.back() - arrivals_.front());
  }
  return s;
}

RplidarCounters RplidarSource::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

std::optional<RplidarDeviceInfo> RplidarSource::deviceInfo() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return device_;
}

std::string RplidarSource::lastError() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_error_;
}

}  // namespace clickgo::hw
