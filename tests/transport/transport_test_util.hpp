#pragma once
/// @file transport_test_util.hpp
/// @brief Helpers of the transport tests: loopback nodes on a private domain, polling waits,
/// a thread-safe mailbox of received samples.

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "clickgo/transport/node.hpp"

namespace clickgo::transport::test {

/// Domains 100..149 belong to the transport tests (one per test, so parallel ctest runs and
/// other areas' tests never see each other).
constexpr int kDomainBase = 100;

inline NodeOptions loopbackOptions(int domain_offset, const std::string& robot_id,
                                   const std::string& name = "test") {
  NodeOptions o;
  o.domain_id = kDomainBase + domain_offset;
  o.robot_id = robot_id;
  o.participant_name = name;
  o.loopback_only = true;
  o.lease_duration_s = 2.0;
  return o;
}

/// Polls pred every 5 ms until it holds or timeout_s passes.
inline bool waitUntil(const std::function<bool()>& pred, double timeout_s = 3.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return pred();
}

/// Collects what a reader's callbacks deliver (they run on Fast DDS threads).
template <class M>
class Mailbox {
 public:
  ReaderCallbacks<M> callbacks() {
    ReaderCallbacks<M> cb;
    cb.on_data = [this](const M& m) {
      std::lock_guard<std::mutex> lock(mutex_);
      samples_.push_back(m);
    };
    cb.on_instance_gone = [this](const std::string& id) {
      std::lock_guard<std::mutex> lock(mutex_);
      gone_.push_back(id);
    };
    cb.on_deadline_missed = [this] {
      std::lock_guard<std::mutex> lock(mutex_);
      ++deadlines_missed_;
    };
    cb.on_liveliness = [this](bool alive) {
      std::lock_guard<std::mutex> lock(mutex_);
      liveliness_.push_back(alive);
    };
    return cb;
  }
  std::vector<M> samples() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_;
  }
  std::size_t count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_.size();
  }
  std::vector<std::string> gone() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return gone_;
  }
  int deadlinesMissed() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return deadlines_missed_;
  }
  std::vector<bool> liveliness() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return liveliness_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<M> samples_;
  std::vector<std::string> gone_;
  int deadlines_missed_ = 0;
  std::vector<bool> liveliness_;
};

/// Writes until the mailbox holds at least one sample (best-effort topics may drop the very
/// first sample right after matching).
template <class M>
bool writeUntilReceived(Writer<M>& writer, const M& message, const Mailbox<M>& box,
                        double timeout_s = 3.0) {
  return waitUntil(
      [&] {
        if (box.count() > 0) {
          return true;
        }
        writer.write(message);
        return waitUntil([&] { return box.count() > 0; }, 0.05);
      },
      timeout_s);
}

}  // namespace clickgo::transport::test
