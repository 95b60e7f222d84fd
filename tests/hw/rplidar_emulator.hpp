#pragma once
// An RPLidar (A1-class, legacy "standard" scan) on one end of a pseudo-terminal pair, for
// the tests of RplidarSource: it answers GET_INFO, GET_HEALTH and the accessory-board query,
// streams 5-byte measurement nodes after SCAN and goes quiet after STOP. The room it "sees"
// is a function of the device's own raw angle (degrees, clockwise from the device's 0 mark).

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
  std::uint64_t revolutionsSent() const { return revolutions_sent_.load(); }
  bool scanning() const { return scanning_.load(); }

 private:
  void run();
  void handleCommand(std::uint8_t cmd);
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
  mutable std::mutex mutex_;
  std::vector<std::uint8_t> commands_;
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
