#pragma once
/// @file tcp_relay.hpp
/// @brief A TCP relay on 127.0.0.1 for the link tests, standing for the internet between a
/// console and a robot's port forward: every connection made to port() is passed on to
/// 127.0.0.1:target, each way with a latency (25 ms by default, an ordinary internet path).
/// freeze(true) stops it reading and forwarding without closing anything, as a link gone
/// dead: the senders' buffers fill and nothing arrives. cut() resets every connection, as a
/// NAT that forgot them. limit(bytes_per_s) makes each direction that slow (0: no limit),
/// as a slow uplink: what cannot pass waits in the senders' buffers.
///
/// Why the latency: on a direct loopback connection Fast DDS 2.9.1's TCP handshake races
/// itself (link_profile.hpp) and some connections never carry data; with the round trip of
/// a real link the races are not hit.

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <deque>
#include <string>
#include <thread>
#include <vector>

namespace clickgo::transport::test {

class TcpRelay {
 public:
  explicit TcpRelay(int target_port, int latency_ms = 25)
      : target_port_(target_port), latency_(std::chrono::milliseconds(latency_ms)) {
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    const int one = 1;
    ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    ::setsockopt(listen_fd_, SOL_SOCKET, SO_RCVBUF, &kSocketBuffer, sizeof kSocketBuffer);
    sockaddr_in a = loopback(0);
    ::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a);
    socklen_t len = sizeof a;
    ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    ::listen(listen_fd_, 16);
    thread_ = std::thread([this] { loop(); });
  }
  ~TcpRelay() {
    stop_ = true;
    thread_.join();
    closeAll();
    ::close(listen_fd_);
  }
  TcpRelay(const TcpRelay&) = delete;
  TcpRelay& operator=(const TcpRelay&) = delete;

  int port() const { return port_; }
  void freeze(bool frozen) { frozen_ = frozen; }
  /// Resets every connection (RST), keeps accepting new ones.
  void cut() { cut_ = true; }
  void limit(double bytes_per_s) { rate_ = bytes_per_s; }
  int connections() const { return connections_.load(); }

 private:
  using Clock = std::chrono::steady_clock;
  struct Chunk {
    Clock::time_point due;
    std::string bytes;
  };
  /// One relayed connection: fd[0] accepted, fd[1] to the target; queue[i] goes to fd[1 - i].
  struct Pair {
    int fd[2] = {-1, -1};
    std::deque<Chunk> queue[2];
    std::size_t queued[2] = {0, 0};  ///< bytes in queue[i]
    double tokens[2] = {0.0, 0.0};   ///< bytes that may pass now (limit)
    Clock::time_point refilled = Clock::now();
    bool dead = false;
  };

  static sockaddr_in loopback(int port) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<uint16_t>(port));
    return a;
  }

  static void reset(int fd) {
    linger l{1, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_LINGER, &l, sizeof l);
    ::close(fd);
  }

  void closeAll() {
    for (auto& p : pairs_) {
      reset(p.fd[0]);
      reset(p.fd[1]);
    }
    pairs_.clear();
    connections_ = 0;
  }

  void acceptOne() {
    const int in = ::accept(listen_fd_, nullptr, nullptr);
    if (in < 0) {
      return;
    }
    const int out = ::socket(AF_INET, SOCK_STREAM, 0);
    ::setsockopt(out, SOL_SOCKET, SO_RCVBUF, &kSocketBuffer, sizeof kSocketBuffer);
    const sockaddr_in target = loopback(target_port_);
    if (::connect(out, reinterpret_cast<const sockaddr*>(&target), sizeof target) != 0) {
      reset(in);
      ::close(out);
      return;
    }
    const int one = 1;
    ::setsockopt(in, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    ::setsockopt(out, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    Pair p;
    p.fd[0] = in;
    p.fd[1] = out;
    pairs_.push_back(std::move(p));
  }

  /// Reads what fd[side] has into queue[side]; false when that end closed.
  bool take(Pair& p, int side) {
    char buffer[64 * 1024];
    const ssize_t n = ::recv(p.fd[side], buffer, sizeof buffer, MSG_DONTWAIT);
    if (n == 0) {
      return false;
    }
    if (n < 0) {
      return errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR;
    }
    p.queue[side].push_back(Chunk{Clock::now() + latency_, std::string(buffer, n)});
    p.queued[side] += static_cast<std::size_t>(n);
    return true;
  }

  /// Sends what is due of queue[side] (and the limit lets pass) to the other end; false when
  /// it closed.
  static bool give(Pair& p, int side, Clock::time_point now, double rate) {
    auto& q = p.queue[side];
    while (!q.empty() && q.front().due <= now) {
      std::string& b = q.front().bytes;
      std::size_t n = b.size();
      if (rate > 0.0) {
        n = std::min(n, static_cast<std::size_t>(std::max(0.0, p.tokens[side])));
        if (n == 0) {
          return true;
        }
        p.tokens[side] -= static_cast<double>(n);
      }
      std::size_t sent = 0;
      while (sent < n) {
        const ssize_t m = ::send(p.fd[1 - side], b.data() + sent, n - sent, MSG_NOSIGNAL);
        if (m <= 0) {
          return false;
        }
        sent += static_cast<std::size_t>(m);
      }
      p.queued[side] -= n;
      if (n == b.size()) {
        q.pop_front();
      } else {
        b.erase(0, n);
      }
    }
    return true;
  }

  void loop() {
    while (!stop_) {
      if (cut_.exchange(false)) {
        closeAll();
      }
      const bool frozen = frozen_;
      std::vector<pollfd> fds;
      fds.push_back(pollfd{listen_fd_, POLLIN, 0});
      if (!frozen) {
        for (const auto& p : pairs_) {  // a full queue reads no more: the sender waits
          fds.push_back(pollfd{p.fd[0], p.queued[0] < kMaxQueued ? short(POLLIN) : short(0), 0});
          fds.push_back(pollfd{p.fd[1], p.queued[1] < kMaxQueued ? short(POLLIN) : short(0), 0});
        }
      }
      ::poll(fds.data(), fds.size(), 2);
      const std::size_t polled = frozen ? 0 : pairs_.size();
      if (fds[0].revents & POLLIN) {
        acceptOne();
      }
      if (frozen) {
        continue;
      }
      for (std::size_t i = 0; i < polled; ++i) {
        Pair& p = pairs_[i];
        for (int side = 0; side < 2; ++side) {
          if (fds[1 + 2 * i + side].revents & (POLLIN | POLLHUP | POLLERR)) {
            p.dead = p.dead || !take(p, side);
          }
        }
      }
      const auto now = Clock::now();
      const double rate = rate_;
      for (auto& p : pairs_) {
        const double dt = std::chrono::duration<double>(now - p.refilled).count();
        p.refilled = now;
        for (double& t : p.tokens) {
          t = std::min(t + rate * dt, 16.0 * 1024.0);  // bursts of at most 16 KB
        }
        p.dead = p.dead || !give(p, 0, now, rate) || !give(p, 1, now, rate);
      }
      for (auto& p : pairs_) {
        if (p.dead) {
          reset(p.fd[0]);
          reset(p.fd[1]);
        }
      }
      pairs_.erase(
          std::remove_if(pairs_.begin(), pairs_.end(), [](const Pair& p) { return p.dead; }),
          pairs_.end());
      connections_ = static_cast<int>(pairs_.size());
    }
  }

  static constexpr std::size_t kMaxQueued = 256 * 1024;
  static constexpr int kSocketBuffer = 256 * 1024;  ///< so that a slow link pushes back soon

  int target_port_;
  Clock::duration latency_;
  std::atomic<double> rate_{0.0};
  int listen_fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<bool> frozen_{false};
  std::atomic<bool> cut_{false};
  std::atomic<int> connections_{0};
  std::vector<Pair> pairs_;  ///< loop thread only
  std::thread thread_;
};

}  // namespace clickgo::transport::test
