/// @file shutdown.cpp
/// @brief SIGINT/SIGTERM: the handler only stores to a lock-free atomic (async-signal-safe).

#include "clickgo/transport/shutdown.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <thread>

namespace clickgo::transport {

namespace {

std::atomic<bool> g_shutdown{false};
std::atomic<bool> g_installed{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal flag must be lock-free");

extern "C" void clickgoOnSignal(int /*signal*/) {
  g_shutdown.store(true);
  // A second Ctrl-C (or SIGTERM) ends a teardown that hangs: back to the default action.
  // sigaction() is async-signal-safe.
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  sigaction(SIGINT, &dfl, nullptr);
  sigaction(SIGTERM, &dfl, nullptr);
}

}  // namespace

void installShutdownHandlers() {
  if (g_installed.exchange(true)) {
    return;
  }
  struct sigaction action {};
  action.sa_handler = clickgoOnSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool shutdownRequested() {
  return g_shutdown.load();
}

void requestShutdown() {
  g_shutdown.store(true);
}

bool waitForShutdown(double timeout_s) {
  // A signal handler cannot notify a condition variable, so this polls the flag.
  constexpr auto kPoll = std::chrono::milliseconds(10);
  const auto deadline =
      std::chrono::steady_clock::now() +
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(std::isfinite(timeout_s) ? std::max(0.0, timeout_s) : 1e9));
  while (!g_shutdown.load()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) {
      return false;
    }
    std::this_thread::sleep_for(
        std::min<std::chrono::steady_clock::duration>(kPoll, deadline - now));
  }
  return true;
}

}  // namespace clickgo::transport
