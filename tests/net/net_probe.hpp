#pragma once
// Traffic for the network tests, from sockets that ImpairedNetwork::socketIn() made in the
// namespaces: UDP probes stamped with this process's monotonic clock (every namespace shares
// it, so one-way delays are measurable), a UDP serving thread, a TCP bulk transfer.

#include <netinet/in.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "impaired_network.hpp"

namespace clickgo::test {

int64_t monotonicNs();
sockaddr_in addressOf(const char* ip, uint16_t port);
std::string ipOf(const sockaddr_in& address);
double median(std::vector<double> values);

/// A file descriptor closed on destruction.
class Fd {
 public:
  explicit Fd(int fd = -1) : fd_(fd) {}
  ~Fd();
  Fd(Fd&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

/// A UDP socket in host's namespace bound to port (0: any); throws on failure.
Fd udpSocket(const ImpairedNetwork& net, Host host, uint16_t port = 0);

/// What the probes carry.
struct Probe {
  uint32_t magic = 0x43474e50;  // "CGNP"
  uint32_t seq = 0;
  int64_t sent_ns = 0;      ///< when the first sender sent it
  int64_t returned_ns = 0;  ///< when an echo sent it back (0: not echoed)
};
bool sendProbe(int fd, const sockaddr_in& to, const Probe& probe);
bool parseProbe(const std::string& data, Probe* probe);

/// Serves a UDP socket on a thread: handler gets each datagram, its sender and the socket.
class UdpLoop {
 public:
  using Handler = std::function<void(int fd, const std::string& data, const sockaddr_in& from)>;
  UdpLoop(Fd fd, Handler handler);
  ~UdpLoop();
  UdpLoop(const UdpLoop&) = delete;
  UdpLoop& operator=(const UdpLoop&) = delete;
  int fd() const { return fd_.get(); }

 private:
  Fd fd_;
  Handler handler_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// An echo for probes: sends each one back to its sender stamped with returned_ns.
UdpLoop::Handler probeEcho();

/// Sends count probes from fd to `to`, one each interval_ms, and collects the echoes until
/// wait_ms after the last send. The round trips (ms) of those that came back, in seq order;
/// the one-way delays back (echo to here) in *down_ms when given.
std::vector<double> probeRoundTrips(int fd, const sockaddr_in& to, int count, double interval_ms,
                                    double wait_ms, std::vector<double>* down_ms = nullptr);

/// ping from `from` to `to` (count echoes, interval_s apart): the round trips (ms) of the
/// replies; the exit status and output in *status / *output when given.
std::vector<double> pingMs(ImpairedNetwork& net, Host from, const std::string& to, int count,
                           double interval_s, int* status = nullptr, std::string* output = nullptr);

/// A TCP transfer of duration_s between a fresh listener in the server namespace and a
/// client in client_host (upload: client to server); the goodput in Mbit/s measured at the
/// receiver after the first warmup_s. Throws on socket errors.
double tcpBulkMbit(const ImpairedNetwork& net, Host client_host, bool upload, double duration_s,
                   double warmup_s = 0.5);

}  // namespace clickgo::test
