#pragma once
// Helpers of the console end-to-end test: child processes, the agent's JSON log, X tools.

#include <sys/types.h>

#include <atomic>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace clickgo::e2e {

/// Seconds on the steady clock.
double nowS();
/// Runs a shell command, returns its stdout (trailing newline removed) and sets *rc.
std::string run(const std::string& command, int* rc = nullptr);
bool fileExecutable(const std::string& path);
/// Why an end-to-end test cannot run here (the agent at agent_path not built, xdotool or
/// ImageMagick's import missing, no X display), or nullopt when it can (exit 77 = skipped).
std::optional<std::string> whyNotRunnable(const std::string& agent_path);
/// The whole content of a file ("" if it cannot be read).
std::string readFile(const std::string& path);
/// Waits until the file contains text after its first `from` bytes (a process's stdout).
/// @return the byte offset just past the match, or nullopt after timeout_s.
std::optional<std::size_t> waitForText(const std::string& path, const std::string& text,
                                       double timeout_s, std::size_t from = 0);

/// A child process with stdout (and stderr) to files.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::string& stdout_path,
        const std::string& stderr_path, const std::map<std::string, std::string>& env = {});
  ~Child();
  pid_t pid() const { return pid_; }
  bool running();
  void signal(int sig);
  /// Sends sig, waits up to timeout_s, then SIGKILL. Returns the exit status.
  int stop(int sig, double timeout_s);

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  int status_ = 0;
};

/// One line of the agent's --log-json output, stamped with its arrival (steady clock).
struct LogEvent {
  double arrival_s = 0.0;
  nlohmann::json j;
};

/// Follows a growing file of JSON lines in a thread.
class JsonLogFollower {
 public:
  explicit JsonLogFollower(std::string path);
  ~JsonLogFollower();
  std::vector<LogEvent> events() const;
  /// Waits for an event after `after_s` (arrival) matching event name and, if given, state.
  std::optional<LogEvent> waitFor(const std::string& event, const std::string& state,
                                  double after_s, double timeout_s) const;
  /// The last sim_truth that arrived before `before_s` (or any, if before_s < 0).
  std::optional<LogEvent> lastTruth(double before_s = -1.0) const;

 private:
  void loop();
  std::string path_;
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  std::vector<LogEvent> events_;
  std::thread thread_;
};

}  // namespace clickgo::e2e
