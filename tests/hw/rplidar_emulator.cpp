#include "rplidar_emulator.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace clickgo::test_support {

namespace {
constexpr std::uint8_t kSync1 = 0xA5;
constexpr std::uint8_t kSync2 = 0x5A;

double nowSteady() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

RplidarEmulator::RplidarEmulator(std::string pty_path, RangeAtRaw room, Options options)
    : path_(std::move(pty_path)), room_(std::move(room)), options_(options) {}

RplidarEmulator::~RplidarEmulator() {
  stop();
}

bool RplidarEmulator::start(std::string* error) {
  fd_ = ::open(path_.c_str(), O_RDWR | O_NOCTTY);
  if (fd_ < 0) {
    if (error)
      *error = "cannot open " + path_ + ": " + std::strerror(errno);
    return false;
  }
  termios tio{};
  if (::tcgetattr(fd_, &tio) == 0) {
    ::cfmakeraw(&tio);
    ::tcsetattr(fd_, TCSANOW, &tio);
  }
  running_ = true;
  thread_ = std::thread([this] { run(); });
  return true;
}

void RplidarEmulator::stop() {
  running_ = false;
  if (thread_.joinable())
    thread_.join();
  if (fd_ >= 0)
    ::close(fd_);
  fd_ = -1;
}

std::vector<std::uint8_t> RplidarEmulator::commands() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return commands_;
}

std::vector<int> RplidarEmulator::motorPwms() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pwms_;
}

std::uint16_t RplidarEmulator::angleQ6(int i, int n) {
  return static_cast<std::uint16_t>(std::lround((i + 0.5) * 360.0 / n * 64.0));
}

void RplidarEmulator::writeAll(const std::vector<std::uint8_t>& bytes) {
  std::size_t done = 0;
  while (done < bytes.size() && running_) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno != EINTR && errno != EAGAIN) {
      return;
    }
  }
}

void RplidarEmulator::handleCommand(std::uint8_t cmd, const std::vector<std::uint8_t>& payload) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    commands_.push_back(cmd);
    if (cmd == 0xF0 && payload.size() == 2)
      pwms_.push_back(payload[0] | (payload[1] << 8));
  }
  switch (cmd) {
    case 0x50: {  // GET_INFO: model, firmware 1.15 (below 1.17: the legacy standard scan, no
                  // express mode), hw, serial
      std::vector<std::uint8_t> r{kSync1, kSync2, 0x14, 0x00, 0x00, 0x00, 0x04};
      r.push_back(0x18);  // model
      r.push_back(15);    // firmware minor
      r.push_back(1);     // firmware major
      r.push_back(7);     // hardware
      for (int i = 0; i < 16; ++i)
        r.push_back(static_cast<std::uint8_t>(0xC0 + i));
      writeAll(r);
      break;
    }
    case 0x52:  // GET_HEALTH
      writeAll({kSync1, kSync2, 0x03, 0x00, 0x00, 0x00, 0x06, options_.health_status, 0x00, 0x00});
      break;
    case 0xFF:  // accessory board flag: bit 0 = motor control board (else an A1: motor on DTR)
      writeAll({kSync1, kSync2, 0x04, 0x00, 0x00, 0x00, 0xFF,
                static_cast<std::uint8_t>(options_.motor_board ? 1 : 0), 0x00, 0x00, 0x00});
      break;
    case 0x20:  // SCAN
    case 0x21:  // FORCE_SCAN
      writeAll({kSync1, kSync2, 0x05, 0x00, 0x00, 0x40, 0x81});
      scanning_ = true;
      break;
    case 0x25:  // STOP
    case 0x40:  // RESET
      scanning_ = false;
      break;
    default:
      break;
  }
}

void RplidarEmulator::sendRevolution() {
  std::vector<std::uint8_t> out;
  const int n = options_.nodes_per_revolution;
  out.reserve(static_cast<std::size_t>(n) * 5);
  if (options_.garble) {
    for (int i = 0; i < n * 5; ++i) {
      rng_ = rng_ * 1103515245u + 12345u;
      out.push_back(static_cast<std::uint8_t>(rng_ >> 16));
    }
  } else {
    for (int i = 0; i < n; ++i) {
      const double raw_deg = (i + 0.5) * 360.0 / n;
      const double r_m = room_(raw_deg);
      const bool start = (i == 0);
      const std::uint8_t quality = r_m > 0.0 ? 47 : 0;
      const std::uint16_t angle_q6 = angleQ6(i, n);
      const std::uint16_t angle_field = static_cast<std::uint16_t>((angle_q6 << 1) | 1);
      const auto dist_q2 =
          r_m > 0.0 ? static_cast<std::uint16_t>(std::lround(r_m * 1000.0 * 4.0)) : 0;
      out.push_back(static_cast<std::uint8_t>((quality << 2) | (start ? 0x1 : 0x2)));
      out.push_back(static_cast<std::uint8_t>(angle_field & 0xFF));
      out.push_back(static_cast<std::uint8_t>(angle_field >> 8));
      out.push_back(static_cast<std::uint8_t>(dist_q2 & 0xFF));
      out.push_back(static_cast<std::uint8_t>(dist_q2 >> 8));
      if (options_.junk_every_nodes > 0 && (i + 1) % options_.junk_every_nodes == 0) {
        for (int k = 0; k < options_.junk_bytes; ++k) {
          rng_ = rng_ * 1103515245u + 12345u;
          out.push_back(static_cast<std::uint8_t>(rng_ >> 16));
        }
        junk_sent_ += static_cast<std::uint64_t>(options_.junk_bytes);
      }
    }
  }
  writeAll(out);
  ++revolutions_sent_;
}

void RplidarEmulator::run() {
  // Command parser: A5 cmd [size payload checksum] (the payload only for cmd >= 0x80).
  enum class St { Sync, Cmd, Len, Payload, Checksum } st = St::Sync;
  std::uint8_t cmd = 0;
  std::uint8_t checksum = 0;
  int remaining = 0;
  std::vector<std::uint8_t> payload;
  double next_rev = nowSteady();
  const double period = 1.0 / options_.revolutions_hz;
  while (running_) {
    pollfd p{fd_, POLLIN, 0};
    const int pr = ::poll(&p, 1, 5);
    if (pr > 0 && (p.revents & POLLIN)) {
      std::uint8_t buf[256];
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      for (ssize_t k = 0; k < n; ++k) {
        const std::uint8_t b = buf[k];
        switch (st) {
          case St::Sync:
            if (b == kSync1)
              st = St::Cmd;
            break;
          case St::Cmd:
            cmd = b;
            if (cmd & 0x80) {
              checksum = static_cast<std::uint8_t>(kSync1 ^ cmd);
              payload.clear();
              st = St::Len;
            } else {
              handleCommand(cmd, {});
              st = St::Sync;
            }
            break;
          case St::Len:
            checksum ^= b;
            remaining = b;
            st = remaining > 0 ? St::Payload : St::Checksum;
            break;
          case St::Payload:
            checksum ^= b;
            payload.push_back(b);
            if (--remaining == 0)
              st = St::Checksum;
            break;
          case St::Checksum:
            if (b == checksum) {
              handleCommand(cmd, payload);
            } else {
              ++bad_checksums_;
            }
            st = St::Sync;
            break;
        }
      }
    } else if (pr > 0 && (p.revents & (POLLHUP | POLLERR))) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    const double t = nowSteady();
    if (scanning_ && t >= next_rev) {
      sendRevolution();
      next_rev = t + period;
    } else if (!scanning_) {
      next_rev = t;
    }
  }
}

bool PtyPair::socatAvailable() {
  return std::system("command -v socat >/dev/null 2>&1") == 0;
}

PtyPair::PtyPair(const std::string& dir) : a_(dir + "/a"), b_(dir + "/b") {
  if (!socatAvailable())
    return;
  const std::string a_arg = "pty,raw,echo=0,link=" + a_;
  const std::string b_arg = "pty,raw,echo=0,link=" + b_;
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_RDWR);
    if (devnull >= 0) {
      ::dup2(devnull, 1);
      ::dup2(devnull, 2);
    }
    ::execlp("socat", "socat", a_arg.c_str(), b_arg.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  if (pid < 0)
    return;
  pid_ = pid;
  const double deadline = nowSteady() + 5.0;
  struct stat st {};
  while (nowSteady() < deadline) {
    if (::stat(a_.c_str(), &st) == 0 && ::stat(b_.c_str(), &st) == 0) {
      ok_ = true;
      return;
    }
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

PtyPair::~PtyPair() {
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    int status = 0;
    const double deadline = nowSteady() + 3.0;
    while (::waitpid(pid_, &status, WNOHANG) == 0) {
      if (nowSteady() > deadline) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
}

}  // namespace clickgo::test_support
