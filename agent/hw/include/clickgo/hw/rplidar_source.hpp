#pragma once
/// @file rplidar_source.hpp
/// @brief A Slamtec RPLidar (A1/A2/A3/S1 class, serial, standard scan) as an
/// agent::LidarSource, speaking the RPLidar serial protocol itself (rplidar_protocol.hpp) on
/// a POSIX termios port.
///
/// start() opens the port, stops any scan still running, asks GET_INFO and GET_HEALTH,
/// starts the motor (DTR low; SET_MOTOR_PWM too when the device has a motor control board)
/// and SCAN, then a reader thread parses the node stream. Each revolution (start flag to
/// start flag) becomes an agent::LidarScan: CCW, 0 = forward, in the sensor frame (the
/// device's raw angle theta, clockwise from its 0 mark, looks along pi - theta: the ROS
/// rplidar driver's frame), `bins` beams over the full circle from -pi, each beam the
/// nearest return of the nodes in it, NaN for no return. Stamps are system-clock seconds,
/// the middle of the revolution's arrival. A revolution that may have lost a sector wider
/// than max_gap_deg (garbled bytes), or that is short of nodes against the last few (split
/// by a start flag read from garbled bytes), is not delivered (counted incomplete): an
/// unseen sector must not read as free. The first two revolutions after SCAN only make the
/// reference.
///
/// The reader survives everything: a second of silence restarts the scan (counted in
/// empty_waits), garbled bytes are skipped (garbled_bytes), a port that goes away
/// (unplugged) is counted in hardware_errors, named in lastError() and reopened every half
/// second until the device answers again (reconnects).
///
/// Threads: takeScan(), stats(), counters(), deviceInfo() and lastError() are thread-safe and
/// never block on the device. start() blocks during the handshake (about 2 s at most on a
/// silent port). stop() and the destructor join the reader (within ~0.1 s) and stop the
/// scan and the motor.

#include <atomic>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "clickgo/agent/streams.hpp"
#include "clickgo/hw/rplidar_protocol.hpp"

namespace clickgo::hw {

struct RplidarOptions {
  std::string port = "/dev/ttyUSB0";
  int baud = 115200;         ///< 115200 (A1, A2M8); 256000 (A2M12, A3, S1); any rate works
  core::Pose2D sensor_pose;  ///< the robot file's lidar.pose (sensor in the base frame)
  double sensor_z_m = 0.25;
  double range_max_m = 6.0;   ///< the robot file's lidar range max
  std::size_t bins = 360;     ///< beams per revolution (1 degree)
  double max_gap_deg = 10.0;  ///< a revolution with a wider hole between nodes is dropped
  std::uint16_t motor_pwm = rplidar::kDefaultMotorPwm;  ///< models with a motor board
  double answer_timeout_s = 1.0;                        ///< the wait for each handshake answer
};

/// @brief What the reader saw besides scans (for logs and tests).
struct RplidarCounters {
  std::uint64_t scans = 0;            ///< scans delivered
  std::uint64_t hardware_errors = 0;  ///< the port failed (unplugged, hung up, read error)
  std::uint64_t empty_waits = 0;      ///< a second without bytes while scanning (restarted)
  std::uint64_t dropped = 0;          ///< scans replaced before anyone took them
  std::uint64_t nodes = 0;            ///< measurement nodes decoded
  std::uint64_t garbled_bytes = 0;    ///< bytes skipped to find the nodes again
  std::uint64_t resyncs = 0;          ///< times the node boundaries were lost
  std::uint64_t incomplete = 0;       ///< revolutions not delivered (a hole, short of nodes)
  std::uint64_t reconnects = 0;       ///< the port reopened and the scan restarted
};

/// @brief What the device said at the last handshake.
struct RplidarDeviceInfo {
  rplidar::DeviceInfo info;
  rplidar::Health health;    ///< status 1 (warning) is accepted, 2 (error) refused
  bool motor_board = false;  ///< GET_ACC_BOARD_FLAG: the motor runs on SET_MOTOR_PWM
  int baud = 0;              ///< the rate the serial driver reports (0: it cannot say)
};

class RplidarSource : public agent::LidarSource {
 public:
  explicit RplidarSource(RplidarOptions options);
  ~RplidarSource() override;
  RplidarSource(const RplidarSource&) = delete;
  RplidarSource& operator=(const RplidarSource&) = delete;

  /// @brief Opens the port, checks the device (info, health), starts the motor, the scan and
  /// the reader thread. Throws std::runtime_error naming the port when it cannot (no such
  /// file, not a serial device, no RPLidar answering, health error). Once (again after a
  /// failure).
  void start();
  /// @brief Stops the reader thread, the scan and the motor and closes the port (the
  /// destructor does it).
  void stop();

  std::optional<agent::LidarScan> takeScan() override;
  agent::StreamStats stats() const override;
  RplidarCounters counters() const;
  std::optional<RplidarDeviceInfo> deviceInfo() const;
  /// @brief The last problem on the port ("'/dev/ttyUSB0': the device hung up"), "" if none.
  std::string lastError() const;
  /// @brief True while the port is open and the device scanning.
  bool connected() const { return connected_.load(); }
  const RplidarOptions& options() const { return options_; }

 private:
  struct Impl;
  void run();
  void publish(const rplidar::Revolution& revolution);
  void setError(const std::string& what);

  RplidarOptions options_;
  std::unique_ptr<Impl> impl_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> connected_{false};
  mutable std::mutex mutex_;
  std::optional<agent::LidarScan> latest_;
  RplidarCounters counters_;
  std::optional<RplidarDeviceInfo> device_;
  std::string last_error_;
  std::deque<double> arrivals_;  ///< system-clock seconds of the recent scans (rate)
  std::optional<double> last_local_s_;
};

/// @brief A revolution as a LidarScan (pure; the reader uses it): options.bins beams from
/// -pi (+ half a beam), CCW, ranges binned by rplidar::binRanges, stamped stamp_s.
agent::LidarScan makeLidarScan(const rplidar::Revolution& revolution, const RplidarOptions& options,
                               double stamp_s);

}  // namespace clickgo::hw
