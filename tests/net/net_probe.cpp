#include "net_probe.hpp"

#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <map>
#include <stdexcept>

namespace clickgo::test {

int64_t monotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

sockaddr_in addressOf(const char* ip, uint16_t port) {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(port);
  inet_pton(AF_INET, ip, &address.sin_addr);
  return address;
}

std::string ipOf(const sockaddr_in& address) {
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &address.sin_addr, text, sizeof text);
  return text;
}

double median(std::vector<double> values) {
  if (values.empty()) {
    return 0.0;
  }
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

Fd::~Fd() {
  if (fd_ >= 0) {
    close(fd_);
  }
}

Fd udpSocket(const ImpairedNetwork& net, Host host, uint16_t port) {
  Fd fd(net.socketIn(host, AF_INET, SOCK_DGRAM));
  if (fd.get() < 0) {
    throw std::runtime_error(std::string("udp socket: ") + std::strerror(errno));
  }
  const int buffer = 4 * 1024 * 1024;  // a burst of probes is never lost to a full buffer
  setsockopt(fd.get(), SOL_SOCKET, SO_RCVBUF, &buffer, sizeof buffer);
  const sockaddr_in any = addressOf("0.0.0.0", port);
  if (bind(fd.get(), reinterpret_cast<const sockaddr*>(&any), sizeof any) != 0) {
    throw std::runtime_error(std::string("udp bind: ") + std::strerror(errno));
  }
  return fd;
}

bool sendProbe(int fd, const sockaddr_in& to, const Probe& probe) {
  return sendto(fd, &probe, sizeof probe, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) ==
         static_cast<ssize_t>(sizeof probe);
}

bool parseProbe(const std::string& data, Probe* probe) {
  if (data.size() != sizeof(Probe)) {
    return false;
  }
  std::memcpy(probe, data.data(), sizeof(Probe));
  return probe->magic == Probe{}.magic;
}

UdpLoop::UdpLoop(Fd fd, Handler handler) : fd_(std::move(fd)), handler_(std::move(handler)) {
  thread_ = std::thread([this] {
    char buffer[2048];
    while (!stop_) {
      pollfd pfd{fd_.get(), POLLIN, 0};
      if (poll(&pfd, 1, 20) <= 0) {
        continue;
      }
      sockaddr_in from{};
      socklen_t length = sizeof from;
      const ssize_t n = recvfrom(fd_.get(), buffer, sizeof buffer, MSG_DONTWAIT,
                                 reinterpret_cast<sockaddr*>(&from), &length);
      if (n >= 0) {
        handler_(fd_.get(), std::string(buffer, static_cast<size_t>(n)), from);
      }
    }
  });
}

UdpLoop::~UdpLoop() {
  stop_ = true;
  thread_.join();
}

UdpLoop::Handler probeEcho() {
  return [](int fd, const std::string& data, const sockaddr_in& from) {
    Probe probe;
    if (parseProbe(data, &probe)) {
      probe.returned_ns = monotonicNs();
      sendProbe(fd, from, probe);
    }
  };
}

std::vector<double> probeRoundTrips(int fd, const sockaddr_in& to, int count, double interval_ms,
                                    double wait_ms, std::vector<double>* down_ms) {
  std::map<uint32_t, std::pair<double, double>> back;  // seq -> round trip, way back
  const int64_t start = monotonicNs();
  const auto interval_ns = static_cast<int64_t>(interval_ms * 1e6);
  const int64_t end = start + interval_ns * (count - 1) + static_cast<int64_t>(wait_ms * 1e6);
  int sent = 0;
  while (true) {
    const int64_t now = monotonicNs();
    if (sent < count && now >= start + interval_ns * sent) {
      Probe probe;
      probe.seq = static_cast<uint32_t>(sent++);
      probe.sent_ns = now;
      sendProbe(fd, to, probe);
      continue;
    }
    if (now >= end) {
      break;
    }
    const int64_t next = sent < count ? start + interval_ns * sent : end;
    pollfd pfd{fd, POLLIN, 0};
    const int timeout_ms = static_cast<int>(std::max<int64_t>(0, (next - now) / 1000000));
    if (poll(&pfd, 1, timeout_ms) <= 0) {
      continue;
    }
    char buffer[2048];
    const ssize_t n = recv(fd, buffer, sizeof buffer, MSG_DONTWAIT);
    Probe probe;
    const int64_t at = monotonicNs();
    if (n > 0 && parseProbe(std::string(buffer, static_cast<size_t>(n)), &probe) &&
        probe.returned_ns != 0) {
      back[probe.seq] = {static_cast<double>(at - probe.sent_ns) / 1e6,
                         static_cast<double>(at - probe.returned_ns) / 1e6};
    }
  }
  std::vector<double> round_trips;
  for (const auto& [seq, times] : back) {
    round_trips.push_back(times.first);
    if (down_ms != nullptr) {
      down_ms->push_back(times.second);
    }
  }
  return round_trips;
}

std::vector<double> pingMs(ImpairedNetwork& net, Host from, const std::string& to, int count,
                           double interval_s, int* status, std::string* output) {
  std::string text;
  const int code = net.run(
      from,
      {"ping", "-n", "-c", std::to_string(count), "-i", std::to_string(interval_s), "-W", "2", to},
      &text, 30.0);
  std::vector<double> times;
  for (size_t at = text.find("time="); at != std::string::npos; at = text.find("time=", at + 5)) {
    times.push_back(std::strtod(text.c_str() + at + 5, nullptr));
  }
  if (status != nullptr) {
    *status = code;
  }
  if (output != nullptr) {
    *output = text;
  }
  return times;
}

namespace {

void mustSucceed(bool ok, const char* what) {
  if (!ok) {
    throw std::runtime_error(std::string(what) + ": " + std::strerror(errno));
  }
}

void setTimeout(int fd, int option, double seconds) {
  timeval tv{};
  tv.tv_sec = static_cast<time_t>(seconds);
  tv.tv_usec = static_cast<suseconds_t>((seconds - static_cast<double>(tv.tv_sec)) * 1e6);
  setsockopt(fd, SOL_SOCKET, option, &tv, sizeof tv);
}

/// Writes until done is set (or for limit_s at most).
void writeUntil(int fd, const std::atomic<bool>& done, double limit_s) {
  std::vector<char> chunk(16 * 1024, 'x');
  setTimeout(fd, SO_SNDTIMEO, 0.1);
  const int64_t end = monotonicNs() + static_cast<int64_t>(limit_s * 1e9);
  while (!done && monotonicNs() < end) {
    const ssize_t n = send(fd, chunk.data(), chunk.size(), MSG_NOSIGNAL);
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      break;
    }
  }
}

/// Reads for duration_s from the first byte; the Mbit/s from warmup_s on. What the sender
/// still has buffered is never waited for.
double readRate(int fd, double duration_s, double warmup_s) {
  setTimeout(fd, SO_RCVTIMEO, 0.2);
  std::vector<char> buffer(64 * 1024);
  int64_t first_ns = 0;
  int64_t mark_ns = 0;
  int64_t last_ns = 0;
  uint64_t total = 0;
  uint64_t at_mark = 0;
  const int64_t give_up_ns = monotonicNs() + static_cast<int64_t>((duration_s + 5.0) * 1e9);
  while (monotonicNs() < give_up_ns) {
    const ssize_t n = recv(fd, buffer.data(), buffer.size(), 0);
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
      break;
    }
    if (n < 0) {
      continue;
    }
    const int64_t now = monotonicNs();
    if (first_ns == 0) {
      first_ns = now;
    }
    if (mark_ns == 0 && now - first_ns >= static_cast<int64_t>(warmup_s * 1e9)) {
      mark_ns = now;
      at_mark = total;
    }
    total += static_cast<uint64_t>(n);
    last_ns = now;
    if (now - first_ns >= static_cast<int64_t>(duration_s * 1e9)) {
      break;
    }
  }
  if (mark_ns == 0 || last_ns <= mark_ns) {
    return 0.0;
  }
  return static_cast<double>(total - at_mark) * 8.0 /
         (static_cast<double>(last_ns - mark_ns) / 1e9) / 1e6;
}

}  // namespace

double tcpBulkMbit(const ImpairedNetwork& net, Host client_host, bool upload, double duration_s,
                   double warmup_s) {
  constexpr uint16_t kPort = 7300;
  Fd listener(net.socketIn(Host::server, AF_INET, SOCK_STREAM));
  mustSucceed(listener.get() >= 0, "tcp socket");
  const int on = 1;
  setsockopt(listener.get(), SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
  const sockaddr_in any = addressOf("0.0.0.0", kPort);
  mustSucceed(bind(listener.get(), reinterpret_cast<const sockaddr*>(&any), sizeof any) == 0,
              "tcp bind");
  mustSucceed(listen(listener.get(), 1) == 0, "tcp listen");
  Fd client(net.socketIn(client_host, AF_INET, SOCK_STREAM));
  mustSucceed(client.get() >= 0, "tcp socket");
  const sockaddr_in server = addressOf(ImpairedNetwork::kServerAddress, kPort);
  setTimeout(client.get(), SO_SNDTIMEO, 5.0);  // bounds connect() too
  mustSucceed(connect(client.get(), reinterpret_cast<const sockaddr*>(&server), sizeof server) == 0,
              "tcp connect");
  pollfd pfd{listener.get(), POLLIN, 0};
  mustSucceed(poll(&pfd, 1, 5000) == 1, "tcp accept (timeout)");
  Fd accepted(accept4(listener.get(), nullptr, nullptr, SOCK_CLOEXEC));
  mustSucceed(accepted.get() >= 0, "tcp accept");
  const int sender = upload ? client.get() : accepted.get();
  const int receiver = upload ? accepted.get() : client.get();
  double mbit = 0.0;
  std::atomic<bool> done{false};
  std::thread reader([&] {
    mbit = readRate(receiver, duration_s, warmup_s);
    done = true;
  });
  writeUntil(sender, done, duration_s + 6.0);
  reader.join();
  return mbit;
}

}  // namespace clickgo::test
