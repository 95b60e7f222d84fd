// clickgo-test-netdelay: a userspace one-way delay for the network tests (this kernel has no
// netem). It binds NFQUEUE queues in the network namespace it runs in and holds each packet of
// a queue for that queue's delay before it ACCEPTs it, so each direction of a link can have its
// own delay:
//
//   clickgo-test-netdelay [--maxlen N] QUEUE:DELAY_MS[:JITTER_MS] ...
//
// e.g. `clickgo-test-netdelay 0:37.5 1:37.5:5` with
//   iptables -A FORWARD -o wan0 -j NFQUEUE --queue-num 0 --queue-bypass
//   iptables -A FORWARD -i wan0 -j NFQUEUE --queue-num 1 --queue-bypass
//
// Jitter: each packet gets DELAY_MS plus a uniform offset in [-JITTER_MS, +JITTER_MS] (never
// below 0), but never leaves before the packet ahead of it: order is kept, as on one link.
// One timerfd for the earliest release, one batch verdict per release (the kernel's packet ids
// of a queue rise, and a queue is released in order).
// A queue that is full accepts at once (fail-open) instead of dropping; with --queue-bypass on
// the rule, packets pass undelayed while no delayer is bound (not started yet, or dead).
// SIGTERM/SIGINT: the packets held are released at once and the program exits with 0.
// It prints nothing but errors.

#include <arpa/inet.h>
#include <linux/netfilter.h>
#include <linux/netlink.h>
#include <signal.h>
#include <sys/poll.h>
#include <sys/signalfd.h>
#include <sys/socket.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <random>
#include <string>
#include <vector>

extern "C" {
#include <libnetfilter_queue/libnetfilter_queue.h>
}

namespace {

int64_t nowNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

struct Held {
  uint32_t id;
  int64_t release_ns;
};

struct Queue {
  uint16_t number = 0;
  double delay_ms = 0.0;
  double jitter_ms = 0.0;
  nfq_q_handle* handle = nullptr;
  std::deque<Held> held;
  int64_t last_release_ns = 0;
  std::mt19937_64 rng{std::random_device{}()};
  bool failed = false;
};

int64_t releaseTime(Queue& q, int64_t arrival_ns) {
  double delay_ms = q.delay_ms;
  if (q.jitter_ms > 0.0) {
    delay_ms += std::uniform_real_distribution<double>(-q.jitter_ms, q.jitter_ms)(q.rng);
  }
  const int64_t release = arrival_ns + static_cast<int64_t>(std::max(delay_ms, 0.0) * 1e6);
  return std::max(release, q.last_release_ns);  // never before the packet ahead of it
}

int onPacket(nfq_q_handle* /*qh*/, nfgenmsg* /*msg*/, nfq_data* nfa, void* data) {
  auto* q = static_cast<Queue*>(data);
  const nfqnl_msg_packet_hdr* header = nfq_get_msg_packet_hdr(nfa);
  if (header == nullptr) {
    return 0;
  }
  const uint32_t id = ntohl(header->packet_id);
  const int64_t release = releaseTime(*q, nowNs());
  q->last_release_ns = release;
  q->held.push_back({id, release});
  return 0;
}

/// Accepts the held packets of q due by now_ns (all of them when now_ns is INT64_MAX).
void release(Queue& q, int64_t now_ns) {
  bool any = false;
  uint32_t last_id = 0;
  while (!q.held.empty() && q.held.front().release_ns <= now_ns) {
    last_id = q.held.front().id;
    q.held.pop_front();
    any = true;
  }
  if (any && nfq_set_verdict_batch(q.handle, last_id, NF_ACCEPT) < 0 && !q.failed) {
    std::fprintf(stderr, "clickgo-test-netdelay: verdict on queue %u failed: %s\n", q.number,
                 std::strerror(errno));
    q.failed = true;  // said once; the kernel fails open once the queue is full
  }
}

bool parseSpec(const char* text, Queue* q) {
  unsigned number = 0;
  double delay = 0.0;
  double jitter = 0.0;
  int used = 0;
  const int n = std::sscanf(text, "%u:%lf%n:%lf%n", &number, &delay, &used, &jitter, &used);
  if (n < 2 || text[used] != '\0' || number > 65535 || delay < 0.0 || jitter < 0.0) {
    return false;
  }
  q->number = static_cast<uint16_t>(number);
  q->delay_ms = delay;
  q->jitter_ms = jitter;
  return true;
}

int usage() {
  std::fprintf(stderr,
               "usage: clickgo-test-netdelay [--maxlen N] QUEUE:DELAY_MS[:JITTER_MS] ...\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  uint32_t maxlen = 10000;
  std::deque<Queue> queues;  // deque: the callbacks keep pointers to the elements
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--maxlen" && i + 1 < argc) {
      maxlen = static_cast<uint32_t>(std::strtoul(argv[++i], nullptr, 10));
      continue;
    }
    Queue q;
    if (!parseSpec(argv[i], &q)) {
      return usage();
    }
    queues.push_back(std::move(q));
  }
  if (queues.empty() || maxlen == 0) {
    return usage();
  }

  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  sigprocmask(SIG_BLOCK, &signals, nullptr);
  const int signal_fd = signalfd(-1, &signals, SFD_CLOEXEC | SFD_NONBLOCK);
  const int timer_fd = timerfd_create(CLOCK_MONOTONIC, TFD_CLOEXEC | TFD_NONBLOCK);
  nfq_handle* h = nfq_open();
  if (signal_fd < 0 || timer_fd < 0 || h == nullptr) {
    std::fprintf(stderr, "clickgo-test-netdelay: set-up failed: %s\n", std::strerror(errno));
    return 1;
  }
  if (nfq_bind_pf(h, AF_INET) < 0) {
    std::fprintf(stderr, "clickgo-test-netdelay: nfq_bind_pf: %s\n", std::strerror(errno));
    return 1;
  }
  for (Queue& q : queues) {
    q.handle = nfq_create_queue(h, q.number, &onPacket, &q);
    if (q.handle == nullptr) {
      std::fprintf(stderr, "clickgo-test-netdelay: cannot bind queue %u: %s\n", q.number,
                   std::strerror(errno));
      return 1;
    }
    // Metadata only: the verdict needs the id, not the payload.
    if (nfq_set_mode(q.handle, NFQNL_COPY_META, 0) < 0 ||
        nfq_set_queue_maxlen(q.handle, maxlen) < 0 ||
        nfq_set_queue_flags(q.handle, NFQA_CFG_F_FAIL_OPEN, NFQA_CFG_F_FAIL_OPEN) < 0) {
      std::fprintf(stderr, "clickgo-test-netdelay: cannot configure queue %u: %s\n", q.number,
                   std::strerror(errno));
      return 1;
    }
  }
  const int nl_fd = nfq_fd(h);
  nfnl_rcvbufsiz(nfq_nfnlh(h), 8 * 1024 * 1024);
  const int on = 1;
  // An overrun loses notifications, not the packets (they stay queued, then fail open).
  setsockopt(nl_fd, SOL_NETLINK, NETLINK_NO_ENOBUFS, &on, sizeof on);

  std::vector<char> buffer(64 * 1024);
  bool running = true;
  int exit_code = 0;
  int64_t armed_ns = INT64_MAX;  // when the timer fires (INT64_MAX: disarmed)
  while (running) {
    pollfd fds[3] = {{nl_fd, POLLIN, 0}, {timer_fd, POLLIN, 0}, {signal_fd, POLLIN, 0}};
    if (poll(fds, 3, -1) < 0) {
      if (errno == EINTR) {
        continue;
      }
      std::fprintf(stderr, "clickgo-test-netdelay: poll: %s\n", std::strerror(errno));
      exit_code = 1;
      break;
    }
    if (fds[2].revents != 0) {
      running = false;
    }
    if (fds[0].revents != 0) {
      for (;;) {
        const ssize_t n = recv(nl_fd, buffer.data(), buffer.size(), MSG_DONTWAIT);
        if (n < 0) {
          if (errno != EAGAIN && errno != EINTR && errno != ENOBUFS) {
            std::fprintf(stderr, "clickgo-test-netdelay: recv: %s\n", std::strerror(errno));
            running = false;
            exit_code = 1;
          }
          break;
        }
        nfq_handle_packet(h, buffer.data(), static_cast<int>(n));
      }
    }
    if (fds[1].revents != 0) {
      uint64_t expirations = 0;
      if (read(timer_fd, &expirations, sizeof expirations) < 0 && errno != EAGAIN) {
        std::fprintf(stderr, "clickgo-test-netdelay: timerfd: %s\n", std::strerror(errno));
      }
    }
    const int64_t now = running ? nowNs() : INT64_MAX;
    int64_t next = INT64_MAX;
    for (Queue& q : queues) {
      release(q, now);
      if (!q.held.empty()) {
        next = std::min(next, q.held.front().release_ns);
      }
    }
    if (next != armed_ns) {  // a packet behind others does not move the timer
      itimerspec when{};     // all zero: disarmed
      if (next != INT64_MAX) {
        when.it_value.tv_sec = static_cast<time_t>(next / 1000000000);
        when.it_value.tv_nsec = static_cast<long>(next % 1000000000);
      }
      timerfd_settime(timer_fd, TFD_TIMER_ABSTIME, &when, nullptr);
      armed_ns = next;
    }
  }
  for (Queue& q : queues) {
    release(q, INT64_MAX);
    nfq_destroy_queue(q.handle);
  }
  nfq_close(h);
  return exit_code;
}
