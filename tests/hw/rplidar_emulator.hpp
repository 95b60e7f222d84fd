#pragma once
// An RPLidar (legacy "standard" scan) on one end of a pseudo-terminal pair, for the tests of
// RplidarSource: it answers GET_INFO, GET_HEALTH and the accessory-board query (optionally a
// motor board taking SET_MOTOR_PWM), streams 5-byte measurement nodes after SCAN (node i of n
// at raw (i + 0.5) * 360 / n degrees, optionally with junk bytes between nodes) and goes quiet
// after STOP or RESET. The room it "sees" is a function of the device's own raw angle
// (degrees, clockwise from the device's 0 mark). Its node encoding is its own, written from
// the protocol, not the code under test's.

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace clickgo::test_support {

class RplidarEmulator {
 public:
  /// Range in metres at a raw device angle (degrees, clockwise); <= 0 means no return.
  using RangeAtRaw = std::function<double(double raw_deg)>;

  struct Options {
    int nodes_per_revolution = 360;
    double revolutions_hz = 10.0;
    std::uint8_t health_status = 0;  ///< 0 good, 1 warning, 2 error
    bool garble = false;             ///< stream random bytes instead of nodes after SCAN
    int junk_every_nodes = 0;        ///< > 0: junk bytes after every that many nodes
    int junk_bytes = 1;              ///< how many junk bytes each time (1..4)
    bool motor_board = false;        ///< GET_ACC_BOARD_FLAG says the motor runs on PWM
  };

  RplidarEmulator(std::string pty_path, RangeAtRaw room, Options options);
  ~RplidarEmulator();
  RplidarEmulator(const RplidarEmulator&) = delete;
  RplidarEmulator& operator=(const RplidarEmulator&) = delete;

  /// Opens the pty end and starts answering. False (with a reason) when it cannot.
  bool start(std::string* error = nullptr);
  void stop();

  /// Command bytes received so far, in order (0x50, 0x52, 0x20, 0x25, 0xFF...).
  std::vector<std::uint8_t> commands() const;
  /// SET_MOTOR_PWM values received, in order.
  std::vector<int> motorPwms() const;
  /// Requests whose checksum was wrong.
  std::uint64_t badChecksums() const { return bad_checksums_.load(); }
  std::uint64_t revolutionsSent() const { return revolutions_sent_.load(); }
  std::uint64_t junkBytesSent() const { return junk_sent_.load(); }
  bool scanning() const { return scanning_.load(); }
  /// The device stops streaming by itself (as after a protection stop) until the next SCAN.
  void haltScan() { scanning_ = false; }
  /// Node i of a revolution of n: its raw angle in q6 (as sent).
  static std::uint16_t angleQ6(int i, int n);

 private:
  void run();
  void handleCommand(std::uint8_t cmd, const std::vector<std::uint8_t>& payload);
  void sendRevolution();
  void writeAll(const std::vector<std::uint8_t>& bytes);

  std::string path_;
  RangeAtRaw room_;
  Options options_;
  int fd_ = -1;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> scanning_{false};
  std::atomic<std::uint64_t> revolutions_sent_{0};
  std::atomic<std::uint64_t> junk_sent_{0};
  std::atomic<std::uint64_t> bad_checksums_{0};
  mutable std::mutex mutex_;
  std::vector<std::uint8_t> commands_;
  std::vector<int> pwms_;
  std::uint32_t rng_ = 12345;
};

/// socat linking two ptys (raw, no echo) at dir/a and dir/b; stopped at destruction.
class PtyPair {
 public:
  explicit PtyPair(const std::string& dir);
  ~PtyPair();
  PtyPair(const PtyPair&) = delete;
  PtyPair& operator=(const PtyPair&) = delete;
  /// False when socat is missing or the links did not appear within a few seconds.
  bool ok() const { return ok_; }
  const std::string& a() const { return a_; }
  const std::string& b() const { return b_; }
  static bool socatAvailable();

 private:
  std::string a_, b_;
  int pid_ = -1;
  bool ok_ = false;
};

}  // namespace clickgo::test_support
