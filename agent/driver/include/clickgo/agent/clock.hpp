#pragma once
/// @file clock.hpp
/// @brief The injected clock: simulation and tests run on a manual clock, faster than real
/// time and deterministically; the agent on real hardware uses the steady clock.

#include <atomic>
#include <chrono>

namespace clickgo::agent {

class Clock {
 public:
  virtual ~Clock() = default;
  /// @brief Seconds since an arbitrary epoch, monotonic.
  virtual double now_s() const = 0;
};

/// @brief Advanced explicitly (simulation, tests).
class ManualClock final : public Clock {
 public:
  explicit ManualClock(double start_s = 0.0) : t_s_(start_s) {}
  double now_s() const override { return t_s_.load(); }
  void advance(double dt_s) { t_s_.store(t_s_.load() + dt_s); }
  void set(double t_s) { t_s_.store(t_s); }

 private:
  std::atomic<double> t_s_;
};

/// @brief std::chrono::steady_clock.
class SteadyClock final : public Clock {
 public:
  double now_s() const override {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
};

}  // namespace clickgo::agent
