#pragma once
/// @file serial_port.hpp
/// @brief A raw 8N1 serial port on POSIX termios, any baud rate (Linux termios2 for the rates
/// without a Bxxx constant, such as 256000), DTR control, reads with a timeout. Private to
/// clickgo_hw.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace clickgo::hw::detail {

class SerialPort {
 public:
  enum class ReadStatus { data, timeout, lost };

  SerialPort() = default;
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  /// @brief Opens path raw at baud (exclusive: TIOCEXCL). Throws std::runtime_error with the
  /// reason (not a tty, permission, rate refused); the caller adds the port's name.
  void open(const std::string& path, int baud);
  void close();
  bool isOpen() const { return fd_ >= 0; }
  /// The rate the driver reports after setting it (0 when it cannot say).
  int actualBaud() const { return actual_baud_; }

  /// @brief Writes every byte (waiting up to timeout_s); false when the port failed.
  bool write(const std::vector<std::uint8_t>& bytes, double timeout_s = 0.5);
  /// @brief Reads what is there, waiting up to timeout_s for the first byte. `lost`: the
  /// device went away (unplugged, hung up, read error); the port should be closed.
  ReadStatus read(std::vector<std::uint8_t>& out, double timeout_s);
  /// @brief Discards input until the line has been quiet for quiet_s (at most max_s).
  void drain(double quiet_s, double max_s);
  /// @brief Sets (true) or clears (false) DTR; false when the port has no modem lines (a
  /// pty). On A1-style adapters DTR low runs the motor.
  bool setDtr(bool high);
  /// The reason of the last `lost` or failed write.
  const std::string& lastError() const { return last_error_; }

 private:
  int fd_ = -1;
  int actual_baud_ = 0;
  std::string last_error_;
};

/// Sets any baud rate through termios2 (BOTHER); false with errno set when refused.
bool setCustomBaud(int fd, int baud);
/// The output rate the driver reports (termios2), 0 when it cannot say.
int readBaud(int fd);

}  // namespace clickgo::hw::detail
