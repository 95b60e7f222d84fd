#pragma once
/// @file rplidar_source.hpp
/// @brief A Slamtec RPLidar (A1/A2/A3 class, serial) as an agent::LidarSource, through MRPT's
/// mrpt::hwdrivers::CRoboPeakLidar.
///
/// A reader thread calls CRoboPeakLidar::doProcessSimple() in a loop (each call waits for one
/// full revolution, up to the SDK's 2 s timeout) and converts every CObservation2DRangeScan
/// into an agent::LidarScan: CCW, 0 = forward, in the sensor frame (MRPT's own frame of the
/// scanner: the device's raw angle theta, clockwise from its 0 mark, is the direction
/// pi - theta; this is also the ROS rplidar driver's frame). Invalid ranges become NaN.
/// Stamps are system-clock seconds (MRPT's timestamp of the scan, taken when the driver
/// started waiting for that revolution).
///
/// MRPT 2.5.8 binning (read in CRoboPeakLidar.cpp and measured against the emulator): the
/// driver bins each node at index int(angle_z_q14 / 128), i.e. 0.703125 raw degrees per bin,
/// not 1 degree, into 360 bins. So the 360 ranges cover raw angles 0..253.125 degrees only
/// (sensor directions from -73.1 to +180 degrees; about a third of the bins stay empty) and
/// the returns at raw 253..360 degrees (the sensor's right-hand side) are written past the
/// end of MRPT's 360-entry buffer and lost. This class converts with the real bin width
/// (kMrptRawDegPerBin) so the directions it reports are right; the lost sector reads as no
/// return. See agent/hw/README.md.
///
/// Threads: takeScan() and stats() are thread-safe and never block on the device. start()
/// blocks during the handshake (a few seconds at most; longer on a silent device, as the SDK
/// waits 2 s per query). The destructor stops the thread and the motor (up to ~3 s).

#include <atomic>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "clickgo/agent/streams.hpp"

namespace clickgo::hw {

/// Raw device degrees per MRPT output bin (MRPT 2.5.8: 128 q14 units = 90 * 128 / 16384).
inline constexpr double kMrptRawDegPerBin = 90.0 * 128.0 / 16384.0;

struct RplidarOptions {
  std::string port = "/dev/ttyUSB0";
  int baud = 115200;           ///< 115200 (A1, A2M8); 256000 (A2M12, A3, S1)
  core::Pose2D sensor_pose;    ///< the robot file's lidar.pose (sensor in the base frame)
  double sensor_z_m = 0.25;
  double range_max_m = 6.0;    ///< the robot file's lidar range max; MRPT's 6.0 is ignored
};

/// @brief What the reader saw besides scans (for logs and tests).
struct RplidarCounters {
  std::uint64_t scans = 0;            ///< scans converted
  std::uint64_t hardware_errors = 0;  ///< doProcessSimple reported a hardware error (reconnects)
  std::uint64_t empty_waits = 0;      ///< a wait ended without a scan (timeout, garbled stream)
  std::uint64_t dropped = 0;          ///< scans replaced before anyone took them
};

class RplidarSource : public agent::LidarSource {
 public:
  explicit RplidarSource(RplidarOptions options);
  ~RplidarSource() override;
  RplidarSource(const RplidarSource&) = delete;
  RplidarSource& operator=(const RplidarSource&) = delete;

  /// @brief Opens the port, checks the device (info, health), starts the motor, the scan and
  /// the reader thread. Throws std::runtime_error naming the port when it cannot (no such
  /// file, not a serial device, no RPLidar answering, health error). Once only.
  void start();
  /// @brief Stops the reader thread and the motor and closes the port (the destructor does it).
  void stop();

  std::optional<agent::LidarScan> takeScan() override;
  agent::StreamStats stats() const override;
  RplidarCounters counters() const;
  const RplidarOptions& options() const { return options_; }

 private:
  struct Impl;
  void run();

  RplidarOptions options_;
  std::unique_ptr<Impl> impl_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  mutable std::mutex mutex_;
  std::optional<agent::LidarScan> latest_;
  RplidarCounters counters_;
  std::deque<double> arrivals_;  ///< system-clock seconds of the recent scans (rate)
  std::optional<double> last_local_s_;
};

}  // namespace clickgo::hw
