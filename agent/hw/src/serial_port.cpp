#include "serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace clickgo::hw::detail {

namespace {

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The Bxxx constant of a standard rate, or 0 when there is none (then termios2).
speed_t standardSpeed(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
#ifdef B460800
    case 460800:
      return B460800;
#endif
#ifdef B500000
    case 500000:
      return B500000;
#endif
#ifdef B921600
    case 921600:
      return B921600;
#endif
#ifdef B1000000
    case 1000000:
      return B1000000;
#endif
#ifdef B1500000
    case 1500000:
      return B1500000;
#endif
#ifdef B2000000
    case 2000000:
      return B2000000;
#endif
    default:
      return 0;
  }
}

int timeoutMs(double timeout_s) {
  if (!(timeout_s > 0.0))
    return 0;
  return static_cast<int>(std::ceil(std::min(timeout_s, 60.0) * 1000.0));
}

}  // namespace

SerialPort::~SerialPort() {
  close();
}

void SerialPort::open(const std::string& path, int baud) {
  close();
  if (baud <= 0)
    throw std::runtime_error("bad baud rate " + std::to_string(baud));
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0)
    throw std::runtime_error(std::string("cannot open: ") + std::strerror(errno));
  auto fail = [fd](const std::string& what) {
    const std::string reason = what + (errno != 0 ? std::string(": ") + std::strerror(errno) : "");
    ::close(fd);
    throw std::runtime_error(reason);
  };
  errno = 0;
  if (!::isatty(fd))
    fail("not a serial port (not a tty)");
  (void)::ioctl(fd, TIOCEXCL);  // one reader of the lidar (root may still open it)
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0)
    fail("cannot read the port settings");
  ::cfmakeraw(&tio);
  tio.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS | CSTOPB | PARENB | CSIZE);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  const speed_t standard = standardSpeed(baud);
  if (standard != 0) {
    ::cfsetispeed(&tio, standard);
    ::cfsetospeed(&tio, standard);
  }
  if (::tcsetattr(fd, TCSANOW, &tio) != 0)
    fail("cannot set the port raw");
  if (standard == 0 && !setCustomBaud(fd, baud)) {
    fail("the driver refused " + std::to_string(baud) + " baud");
  }
  ::tcflush(fd, TCIOFLUSH);
  const int actual = readBaud(fd);
  if (actual > 0 && std::abs(actual - baud) > baud / 50) {
    errno = 0;
    fail("the driver set " + std::to_string(actual) + " baud instead of " + std::to_string(baud));
  }
  fd_ = fd;
  actual_baud_ = actual;
  last_error_.clear();
}

void SerialPort::close() {
  if (fd_ >= 0)
    ::close(fd_);
  fd_ = -1;
}

bool SerialPort::write(const std::vector<std::uint8_t>& bytes, double timeout_s) {
  if (fd_ < 0)
    return false;
  const double deadline = steadyNow() + timeout_s;
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR)
      continue;
    if (n < 0 && errno != EAGAIN) {
      last_error_ = std::string("write failed: ") + std::strerror(errno);
      return false;
    }
    const double left_s = deadline - steadyNow();
    if (left_s <= 0.0) {
      last_error_ = "write timed out";
      return false;
    }
    pollfd p{fd_, POLLOUT, 0};
    (void)::poll(&p, 1, timeoutMs(left_s));
  }
  return true;
}

SerialPort::ReadStatus SerialPort::read(std::vector<std::uint8_t>& out, double timeout_s) {
  if (fd_ < 0) {
    last_error_ = "port closed";
    return ReadStatus::lost;
  }
  pollfd p{fd_, POLLIN, 0};
  const int pr = ::poll(&p, 1, timeoutMs(timeout_s));
  if (pr == 0 || (pr < 0 && errno == EINTR))
    return ReadStatus::timeout;
  if (pr < 0) {
    last_error_ = std::string("poll failed: ") + std::strerror(errno);
    return ReadStatus::lost;
  }
  if ((p.revents & (POLLERR | POLLNVAL)) != 0 ||
      ((p.revents & POLLHUP) != 0 && (p.revents & POLLIN) == 0)) {
    last_error_ = "the device hung up";
    return ReadStatus::lost;
  }
  const std::size_t before = out.size();
  std::uint8_t buf[4096];
  while (true) {
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n > 0) {
      out.insert(out.end(), buf, buf + n);
      if (static_cast<std::size_t>(n) < sizeof buf)
        break;
      continue;
    }
    if (n < 0 && errno == EINTR)
      continue;
    if (n < 0 && errno == EAGAIN)
      break;
    if (out.size() > before)
      break;  // report the data first; the error comes again
    last_error_ = n == 0 ? std::string("the device hung up")
                         : std::string("read failed: ") + std::strerror(errno);
    return ReadStatus::lost;
  }
  return out.size() > before ? ReadStatus::data : ReadStatus::timeout;
}

void SerialPort::drain(double quiet_s, double max_s) {
  const double deadline = steadyNow() + max_s;
  std::vector<std::uint8_t> junk;
  while (steadyNow() < deadline) {
    junk.clear();
    if (read(junk, quiet_s) != ReadStatus::data)
      return;
  }
}

bool SerialPort::setDtr(bool high) {
  if (fd_ < 0)
    return false;
  int bits = TIOCM_DTR;
  return ::ioctl(fd_, high ? TIOCMBIS : TIOCMBIC, &bits) == 0;
}

}  // namespace clickgo::hw::detail
